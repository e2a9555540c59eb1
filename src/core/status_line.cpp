#include "core/status_line.hpp"

#include <unistd.h>

#include <cstdio>

namespace vp {

StatusLine::StatusLine(bool enabled) : active_(enabled && ::isatty(2) == 1) {}

StatusLine::~StatusLine() { clear(); }

void StatusLine::update(const std::string& text) {
  if (!active_) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ > 0 && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  std::fprintf(stderr, "\r%s%*s", text.c_str(), static_cast<int>(drawn_ > text.size() ? drawn_ - text.size() : 0), "");
  std::fflush(stderr);
  drawn_ = text.size();
}

void StatusLine::clear() {
  if (!active_) return;
  std::lock_guard lock(mutex_);
  if (drawn_ == 0) return;
  std::fprintf(stderr, "\r%*s\r", static_cast<int>(drawn_), "");
  std::fflush(stderr);
  drawn_ = 0;
}

}  // namespace vp
