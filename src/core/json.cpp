#include "core/json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"

namespace vp {

namespace {
// nlohmann reports a number out of range (1e999) as out_of_range, without a
// position: the first number token that overflows a double is found by a
// rescan (strings skipped), and its 1-based byte returned (0: not found).
std::size_t number_overflow_byte(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '"') {  // skip strings
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      continue;
    }
    if ((text[i] == '-' || (text[i] >= '0' && text[i] <= '9'))) {
      std::size_t j = i;
      while (j < text.size() && std::string_view("+-0123456789.eE").find(text[j]) != std::string_view::npos) ++j;
      const std::string token = text.substr(i, j - i);
      char* end = nullptr;
      errno = 0;
      std::strtod(token.c_str(), &end);
      if (errno == ERANGE) return i + 1;
      i = j - 1;
    }
  }
  return 0;
}
}  // namespace

nlohmann::json parse_json(const std::string& text, const std::string& source) {
  int depth = 0;
  bool too_deep = false;
  auto callback = [&](int d, nlohmann::json::parse_event_t event, nlohmann::json&) {
    if (event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start)
      depth = std::max(depth, d + 1);
    if (depth > kMaxJsonDepth) too_deep = true;
    return !too_deep;
  };
  try {
    nlohmann::json j = nlohmann::json::parse(text, callback);
    if (too_deep) throw InputError(source, "", fmt::format("JSON nested deeper than {} levels", kMaxJsonDepth));
    return j;
  } catch (const nlohmann::json::parse_error& e) {
    if (too_deep)
      throw InputError(source, fmt::format("byte {}", e.byte),
                       fmt::format("JSON nested deeper than {} levels", kMaxJsonDepth));
    throw InputError(source, fmt::format("byte {}", e.byte), "invalid JSON");
  } catch (const nlohmann::json::out_of_range& e) {
    const std::size_t byte = number_overflow_byte(text);
    throw InputError(source, byte ? fmt::format("byte {}", byte) : "", "invalid JSON (a number out of range)");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, "", fmt::format("invalid JSON ({})", e.what()));
  }
}

}  // namespace vp
