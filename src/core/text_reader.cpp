#include "core/text_reader.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace vp {

void TextReader::skip_space() {
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (comments_ && c == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      break;
    }
  }
}

bool TextReader::at_end() {
  skip_space();
  return pos_ >= text_.size();
}

void TextReader::fail(const std::string& reason) const {
  throw InputError(file_, fmt::format("line {}", line_), reason);
}

std::string_view TextReader::token(const char* what) {
  skip_space();
  if (pos_ >= text_.size()) fail(fmt::format("unexpected end of file, expected {}", what));
  std::size_t start = pos_;
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') break;
    ++pos_;
  }
  return text_.substr(start, pos_ - start);
}

static std::string shown(std::string_view t) {
  if (t.size() > 40) return std::string(t.substr(0, 40)) + "...";
  return std::string(t);
}

std::int64_t TextReader::integer(const char* what) {
  auto t = token(what);
  std::int64_t v = 0;
  const char* b = t.data();
  if (!t.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) fail(fmt::format("{} out of range: '{}'", what, shown(t)));
  if (ec != std::errc() || p != t.data() + t.size())
    fail(fmt::format("expected an integer ({}), got '{}'", what, shown(t)));
  return v;
}

std::int64_t TextReader::integer(const char* what, std::int64_t lo, std::int64_t hi) {
  auto v = integer(what);
  if (v < lo || v > hi) fail(fmt::format("{} {} out of range [{}, {}]", what, v, lo, hi));
  return v;
}

double TextReader::real(const char* what) {
  auto t = token(what);
  double v = 0;
  const char* b = t.data();
  if (!t.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size())
    fail(fmt::format("expected a number ({}), got '{}'", what, shown(t)));
  if (!std::isfinite(v)) fail(fmt::format("{} is not finite: '{}'", what, shown(t)));
  return v;
}

void TextReader::expect(std::string_view word) {
  auto t = token(std::string(word).c_str());
  if (t != word) fail(fmt::format("expected '{}', got '{}'", word, shown(t)));
}

std::string TextReader::rest_of_line() {
  while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  std::size_t start = pos_;
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  std::size_t end = pos_;
  while (end > start && (text_[end - 1] == ' ' || text_[end - 1] == '\r' || text_[end - 1] == '\t')) --end;
  return std::string(text_.substr(start, end - start));
}

}  // namespace vp
