#include "solvers/child.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

namespace vp {

ChildResult run_in_child(const Termination& term, double deadline_s,
                         const std::function<void(const std::function<void(const std::string&)>& send)>& work) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  // The child inherits copies of the parent's unwritten stdio buffers; a
  // library that flushes stdout in the child (Ipopt does, at the end of a
  // solve) would write them a second time: `vpbench demo > log` showed its
  // table header three times. So nothing is left in them to inherit.
  std::fflush(nullptr);
  std::cout.flush();
  std::cerr.flush();
  pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    auto send = [&](const std::string& bytes) {
      const char* p = bytes.data();
      std::size_t left = bytes.size();
      while (left > 0) {
        ssize_t w = ::write(fds[1], p, left);
        if (w <= 0) ::_exit(1);
        p += w;
        left -= static_cast<std::size_t>(w);
      }
    };
    try {
      work(send);
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  ChildResult result;
  bool eof = false;
  while (!eof) {
    double left = deadline_s - term.elapsed();
    if (left <= 0 || (term.stop() && !term.timed_out())) break;  // deadline, or Ctrl-C
    pollfd pfd{fds[0], POLLIN, 0};
    int rc = ::poll(&pfd, 1, static_cast<int>(std::min(left, 0.05) * 1000) + 1);
    if (rc < 0) break;
    if (rc == 0) continue;
    char buf[1 << 16];
    ssize_t got = ::read(fds[0], buf, sizeof buf);
    if (got < 0) break;
    if (got == 0) eof = true;
    else result.output.append(buf, static_cast<std::size_t>(got));
  }
  ::close(fds[0]);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.finished = eof && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return result;
}

}  // namespace vp
