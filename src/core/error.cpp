#include "core/error.hpp"

namespace vp {

static std::string format_input_error(const std::string& file, const std::string& position, const std::string& reason) {
  std::string s;
  if (!file.empty()) s += file;
  if (!position.empty()) s += (s.empty() ? "" : ":") + position;
  if (!s.empty()) s += ": ";
  return s + reason;
}

InputError::InputError(std::string file, std::string position, std::string reason)
    : std::runtime_error(format_input_error(file, position, reason)),
      file_(std::move(file)),
      position_(std::move(position)),
      reason_(std::move(reason)) {}

}  // namespace vp
