// JSON text to nlohmann::json with every failure of the parser (syntax errors,
// and also numbers out of range, which nlohmann reports as out_of_range rather
// than parse_error; found by fuzzing) turned into an InputError naming the file
// and the byte.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace vp {

// Nesting deeper than this is refused (nlohmann's recursive destructor and
// dump would overflow the stack on ~10^5 levels); vpbench's own files nest 4.
inline constexpr int kMaxJsonDepth = 64;

nlohmann::json parse_json(const std::string& text, const std::string& source);

}  // namespace vp
