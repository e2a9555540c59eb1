// JSON text to nlohmann::json with every failure of the parser (syntax errors,
// and also numbers out of range, which nlohmann reports as out_of_range rather
// than parse_error; found by fuzzing) turned into an InputError naming the file.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace vp {

nlohmann::json parse_json(const std::string& text, const std::string& source);

}  // namespace vp
