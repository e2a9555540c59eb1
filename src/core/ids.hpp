// Strong index types: a face id where a view id is expected does not compile
// (the OR-tools SubsetIndex / ElementIndex idea).
#pragma once
#include <compare>
#include <cstdint>
#include <functional>

namespace vp {

template <class Tag>
class Id {
 public:
  using value_type = std::int32_t;
  constexpr Id() = default;
  constexpr explicit Id(value_type v) : v_(v) {}
  constexpr value_type value() const { return v_; }
  constexpr std::size_t index() const { return static_cast<std::size_t>(v_); }
  constexpr auto operator<=>(const Id&) const = default;

 private:
  value_type v_ = -1;
};

using ViewId = Id<struct ViewTag>;  // a candidate view = a set of the cover
using FaceId = Id<struct FaceTag>;  // a mesh face = an element of the cover
using EdgeId = Id<struct EdgeTag>;  // a unique mesh edge

// The index an id stands for, whether held as an Id or as a raw 16-bit index
// (Instance's short copies of its incidence lists): lets one generic loop
// read either form.
template <class Tag>
constexpr std::size_t index_of(Id<Tag> id) {
  return id.index();
}
constexpr std::size_t index_of(std::uint16_t i) { return i; }

}  // namespace vp

template <class Tag>
struct std::hash<vp::Id<Tag>> {
  std::size_t operator()(vp::Id<Tag> id) const noexcept { return std::hash<std::int32_t>{}(id.value()); }
};
