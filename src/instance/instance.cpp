#include "instance/instance.hpp"

#include <fmt/format.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/memory.hpp"

namespace vp {

void Instance::validate(const std::string& source) const {
  const std::size_t n = num_views(), m = num_faces();
  auto bad = [&](const std::string& pos, const std::string& why) { throw InputError(source, pos, why); };
  if (set_offsets.size() != n + 1 || set_offsets.front() != 0 ||
      set_offsets.back() != static_cast<std::int64_t>(set_faces.size()))
    bad("", "inconsistent set offsets");
  for (std::size_t j = 0; j < n; ++j)
    if (!(std::isfinite(view_cost[j]) && view_cost[j] > 0))
      bad(fmt::format("view {}", j), fmt::format("cost {} must be finite and > 0", view_cost[j]));
  for (std::size_t i = 0; i < m; ++i)
    if (!(std::isfinite(face_weight[i]) && face_weight[i] >= 0))
      bad(fmt::format("face {}", i), fmt::format("weight {} must be finite and >= 0", face_weight[i]));
  for (std::size_t j = 0; j < n; ++j) {
    if (set_offsets[j + 1] < set_offsets[j]) bad(fmt::format("view {}", j), "negative set size");
    for (auto k = set_offsets[j]; k < set_offsets[j + 1]; ++k) {
      auto f = set_faces[k].value();
      if (f < 0 || static_cast<std::size_t>(f) >= m)
        bad(fmt::format("view {}", j), fmt::format("face id {} out of range [0, {})", f, m));
      if (k > set_offsets[j] && set_faces[k - 1].value() >= f)
        bad(fmt::format("view {}", j), fmt::format("face ids not strictly increasing at {}", f));
    }
  }
  if (!views.empty() && views.size() != n) bad("", fmt::format("{} view poses for {} views", views.size(), n));
  if (has_mesh()) {
    if (mesh.triangles.size() != m) bad("", fmt::format("{} triangles for {} faces", mesh.triangles.size(), m));
    for (std::size_t f = 0; f < m; ++f)
      for (auto v : mesh.triangles[f])
        if (v < 0 || static_cast<std::size_t>(v) >= mesh.vertices.size())
          bad(fmt::format("triangle {}", f), fmt::format("vertex {} out of range", v));
  }
  const std::size_t ne = num_edges();
  if (edge_offsets.size() != ne + 1 || edge_offsets.front() != 0 ||
      edge_offsets.back() != static_cast<std::int64_t>(edge_faces.size()))
    bad("", "inconsistent edge offsets");
  for (std::size_t e = 0; e < ne; ++e) {
    if (!(std::isfinite(edge_length[e]) && edge_length[e] >= 0))
      bad(fmt::format("edge {}", e), "length must be finite and >= 0");
    if (edge_offsets[e + 1] <= edge_offsets[e]) bad(fmt::format("edge {}", e), "edge has no adjacent face");
    for (auto k = edge_offsets[e]; k < edge_offsets[e + 1]; ++k) {
      auto f = edge_faces[k].value();
      if (f < 0 || static_cast<std::size_t>(f) >= m)
        bad(fmt::format("edge {}", e), fmt::format("face id {} out of range [0, {})", f, m));
      if (k > edge_offsets[e] && edge_faces[k - 1].value() >= f)
        bad(fmt::format("edge {}", e), "adjacent face ids not strictly increasing");
    }
  }
}

namespace {
// The 16-bit copy of a list of ids below 2^16, on huge pages where the
// kernel gives them (one of the passes over the nonzeros reads it).
template <class Id>
std::vector<std::uint16_t> narrow_copy(const std::vector<Id>& ids) {
  std::vector<std::uint16_t> out;
  out.reserve(ids.size());
  advise_huge_pages(out.data(), ids.size() * sizeof(std::uint16_t));
  out.resize(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) out[k] = static_cast<std::uint16_t>(ids[k].index());
  return out;
}
}  // namespace

// Face -> views from view -> faces: counts give the offsets, then the views
// are written face block by face block, each block's slots (about 2^17)
// few enough to stay in the cache while every view writes its faces of the
// block, a cursor per view walking its sorted list. Scattering the views
// into the whole array at once misses the cache on almost every write once
// the lists outgrow it (docs/performance.md, "Instance files"). Blocks are
// written in parallel; the views of a face stay in increasing order, so the
// lists do not depend on the threads. The 16-bit copy (visit_views_of) is
// written in the same pass.
void Instance::transpose_sets() {
  const std::size_t n = num_views(), m = num_faces(), nnz = set_faces.size();
  face_offsets_.assign(m + 1, 0);
  for (FaceId f : set_faces) ++face_offsets_[f.index() + 1];
  for (std::size_t i = 0; i < m; ++i) face_offsets_[i + 1] += face_offsets_[i];
  face_views_.clear();
  face_views_.reserve(nnz);
  advise_huge_pages(face_views_.data(), nnz * sizeof(ViewId));
  face_views_.resize(nnz);
  short_face_views_.clear();
  if (short_views_) {
    short_face_views_.reserve(nnz);
    advise_huge_pages(short_face_views_.data(), nnz * sizeof(std::uint16_t));
    short_face_views_.resize(nnz);
  }
  // Every block visits every view's cursor: blocks of at least 4n slots keep
  // that below a quarter of the nonzeros (OR-Library rail: 10^6 views).
  const auto block_nonzeros = std::max<std::int64_t>(std::int64_t{1} << 17, 4 * static_cast<std::int64_t>(n));
  std::vector<std::int32_t> block_start{0};
  for (std::size_t f = 1; f < m; ++f)
    if (face_offsets_[f] - face_offsets_[static_cast<std::size_t>(block_start.back())] >= block_nonzeros)
      block_start.push_back(static_cast<std::int32_t>(f));
  block_start.push_back(static_cast<std::int32_t>(m));
  const std::size_t blocks = block_start.size() - 1;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 8), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<std::int64_t> cursor(n);
    for (std::size_t j = 0; j < n; ++j)
      cursor[j] = std::lower_bound(set_faces.begin() + set_offsets[j], set_faces.begin() + set_offsets[j + 1],
                                   FaceId(block_start[range.begin()])) -
                  set_faces.begin();
    std::vector<std::int64_t> next;
    for (std::size_t b = range.begin(); b < range.end(); ++b) {
      const auto first = static_cast<std::size_t>(block_start[b]), last = static_cast<std::size_t>(block_start[b + 1]);
      next.assign(face_offsets_.begin() + static_cast<std::ptrdiff_t>(first),
                  face_offsets_.begin() + static_cast<std::ptrdiff_t>(last));
      for (std::size_t j = 0; j < n; ++j) {
        auto k = cursor[j];
        for (const auto end = set_offsets[j + 1]; k < end && set_faces[k].index() < last; ++k) {
          const auto slot = next[set_faces[k].index() - first]++;
          face_views_[slot] = ViewId(static_cast<std::int32_t>(j));
          if (short_views_) short_face_views_[slot] = static_cast<std::uint16_t>(j);
        }
        cursor[j] = k;
      }
    }
  });
}

void Instance::build_derived(const std::string& source) {
  const std::size_t n = num_views(), m = num_faces();
  const std::size_t ne = num_edges();
  constexpr std::size_t kShort = std::size_t{1} << 16;
  short_faces_ = m <= kShort;
  short_views_ = n <= kShort;
  transpose_sets();
  // The 16-bit copy of the faces where their ids fit (visit_faces_of): 2 bytes
  // more per nonzero, built once here (the views' copy by transpose_sets).
  short_set_faces_ = short_faces_ ? narrow_copy(set_faces) : std::vector<std::uint16_t>{};
  face_edge_offsets_.assign(m + 1, 0);
  for (FaceId f : edge_faces) ++face_edge_offsets_[f.index() + 1];
  for (std::size_t i = 0; i < m; ++i) face_edge_offsets_[i + 1] += face_edge_offsets_[i];
  face_edges_.resize(edge_faces.size());
  {
    std::vector<std::int64_t> next(face_edge_offsets_.begin(), face_edge_offsets_.end() - 1);
    for (std::size_t e = 0; e < ne; ++e)
      for (auto k = edge_offsets[e]; k < edge_offsets[e + 1]; ++k)
        face_edges_[next[edge_faces[k].index()]++] = EdgeId(static_cast<std::int32_t>(e));
  }
  total_weight_ = coverable_weight_ = 0;
  num_coverable_ = 0;
  for (std::size_t i = 0; i < m; ++i) {
    total_weight_ += face_weight[i];
    if (face_offsets_[i + 1] > face_offsets_[i]) {
      coverable_weight_ += face_weight[i];
      ++num_coverable_;
    }
  }
  // Finite weights and costs can still sum to infinity (1e308 each): every
  // coverage fraction and objective would then be NaN or infinite.
  double cost_sum = 0;
  for (double c : view_cost) cost_sum += c;
  if (!std::isfinite(total_weight_))
    throw InputError(source, "faces", "the face weights sum to more than the largest double");
  if (!std::isfinite(cost_sum)) throw InputError(source, "views", "the view costs sum to more than the largest double");
}

void Instance::finalize(const std::string& source) {
  validate(source);
  // The fingerprint reads only the public lists, the transposes write only
  // the derived ones: the two passes run side by side.
  tbb::parallel_invoke([&] { build_derived(source); }, [&] { fingerprint_ = compute_fingerprint(); });
}

std::string Instance::fingerprint() const { return fingerprint_.empty() ? compute_fingerprint() : fingerprint_; }

std::string Instance::compute_fingerprint() const {
  Fnv1a h;
  h.str("vpbench-instance-fingerprint/1");
  h.u64(num_views());
  h.u64(num_faces());
  for (double c : view_cost) h.f64(c);
  for (double w : face_weight) h.f64(w);
  for (auto o : set_offsets) h.u64(static_cast<std::uint64_t>(o));
  for (FaceId f : set_faces) h.u64(static_cast<std::uint64_t>(f.value()));
  h.u64(num_edges());
  for (double l : edge_length) h.f64(l);
  for (auto o : edge_offsets) h.u64(static_cast<std::uint64_t>(o));
  for (FaceId f : edge_faces) h.u64(static_cast<std::uint64_t>(f.value()));
  return h.hex();
}

std::string Instance::meta_value(const std::string& key) const {
  for (const auto& [k, v] : meta)
    if (k == key) return v;
  return {};
}

}  // namespace vp
