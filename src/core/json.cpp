#include "core/json.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace vp {

nlohmann::json parse_json(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source, fmt::format("byte {}", e.byte), "invalid JSON");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, "", fmt::format("invalid JSON ({})", e.what()));
  }
}

}  // namespace vp
