#include "solvers/child.hpp"

#include "core/process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace vp {

namespace {

using Work = std::function<void(const std::function<void(const std::string&)>& send)>;

// Watches the child's scheduler state and CPU time (core/process.hpp). A
// child asleep without using any CPU time for `stall_s` is taken for
// deadlocked, on a lock that another thread of this process held when it
// forked (the fork copies the lock, not its owner). A child that computes,
// or that waits for the CPU on a loaded machine, is running ('R') or gains
// CPU time.
class StallWatch {
 public:
  StallWatch(int pid, double stall_s) : pid_(pid), stall_s_(stall_s) {}
  bool stalled(double now) {
    if (now - checked_ < 0.5) return false;
    checked_ = now;
    const std::optional<ProcessState> st = process_state(pid_);
    if (!st) return false;
    if (st->state != 'S' || st->cpu_ticks != ticks_) {
      ticks_ = st->cpu_ticks;
      active_ = now;
    }
    return now - active_ > stall_s_;
  }

 private:
  int pid_;
  double stall_s_;
  long long ticks_ = -1;
  double checked_ = -1, active_ = 0;
};

ChildResult attempt(const Termination& term, double deadline_s, const Work& work, Progress* progress,
                    const std::string& waiting, double stall_s) {
  const Spawned child = spawn_writer(
      [&](const WriteFn& write) { work([&](const std::string& bytes) { write(bytes.data(), bytes.size()); }); });
  ChildResult result;
  bool eof = false;
  std::string error;
  StallWatch watch(child.pid, stall_s);
  while (!eof) {
    if (progress) progress->heartbeat(waiting);
    if (watch.stalled(term.elapsed())) {
      error = fmt::format("stalled: asleep for {} s without CPU time", stall_s);
      break;
    }
    double left = deadline_s - term.elapsed();
    if (left <= 0 || (term.stop() && !term.timed_out())) {  // deadline, or Ctrl-C
      result.ended_by_parent = true;
      break;
    }
    pollfd pfd{child.fd, POLLIN, 0};
    int rc = ::poll(&pfd, 1, static_cast<int>(std::min(left, 0.05) * 1000) + 1);
    if (rc < 0 && errno == EINTR) continue;  // a signal to this process is not the child's end
    if (rc < 0) {
      error = fmt::format("poll failed: {}", std::strerror(errno));
      break;
    }
    if (rc == 0) continue;
    char buf[1 << 16];
    ssize_t got = ::read(child.fd, buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      error = fmt::format("read failed: {}", std::strerror(errno));
      break;
    }
    if (got == 0)
      eof = true;
    else
      result.output.append(buf, static_cast<std::size_t>(got));
  }
  ::close(child.fd);
  ::kill(child.pid, SIGKILL);
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.finished = eof && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (result.finished) return result;
  if (result.ended_by_parent)
    result.how = term.stop() && !term.timed_out() ? "stopped" : "ended at the deadline";
  else if (!error.empty())
    result.how = error;
  else if (WIFSIGNALED(status))
    result.how = fmt::format("signal {} ({})", WTERMSIG(status), ::strsignal(WTERMSIG(status)));
  else
    result.how = fmt::format("exit {}", WEXITSTATUS(status));
  return result;
}

}  // namespace

ChildResult run_in_child(const Termination& term, double deadline_s, const Work& work, Progress* progress,
                         const std::string& waiting, double stall_s) {
  ChildResult first = attempt(term, deadline_s, work, progress, waiting, stall_s);
  if (first.finished || first.ended_by_parent) return first;
  ChildResult second = attempt(term, deadline_s, work, progress, waiting, stall_s);
  second.retried_after = first.how;
  return second;
}

}  // namespace vp
