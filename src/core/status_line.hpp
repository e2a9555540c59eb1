// A progress line for long work: on a terminal's stderr it is redrawn in
// place at most four times a second and cleared at the end; elsewhere (a
// file, a pipe, a campaign log) it prints nothing, so logs stay clean.
#pragma once
#include <chrono>
#include <mutex>
#include <string>

namespace vp {

class StatusLine {
 public:
  // enabled = false (e.g. --quiet) keeps it silent even on a terminal.
  explicit StatusLine(bool enabled);
  ~StatusLine();
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;

  bool active() const { return active_; }
  // Thread-safe; a call that finds another one drawing, or comes within a
  // quarter second of the last drawing, returns at once.
  void update(const std::string& text);
  // Erases the line (before printing a normal message).
  void clear();

 private:
  bool active_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
  std::size_t drawn_ = 0;
};

}  // namespace vp
