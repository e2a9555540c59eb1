// A whitespace token reader over an in-memory file that knows its line number,
// so every parse error names file, line and reason (never a crash).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace vp {

class TextReader {
 public:
  TextReader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  bool at_end();                             // only whitespace (and # comments if enabled) left
  std::string_view token(const char* what);  // next token, error at end of file
  std::int64_t integer(const char* what);
  std::int64_t integer(const char* what, std::int64_t lo, std::int64_t hi);
  double real(const char* what);  // finite only
  void expect(std::string_view word);
  std::string rest_of_line();  // the remainder of the current line, trimmed
  [[noreturn]] void fail(const std::string& reason) const;
  std::size_t line() const { return line_; }
  const std::string& file() const { return file_; }
  void set_comments(bool on) { comments_ = on; }

 private:
  void skip_space();
  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  bool comments_ = false;
};

}  // namespace vp
