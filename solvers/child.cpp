#include "solvers/child.hpp"

#include "core/process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

namespace vp {

ChildResult run_in_child(const Termination& term, double deadline_s,
                         const std::function<void(const std::function<void(const std::string&)>& send)>& work,
                         Progress* progress, const std::string& waiting) {
  const Spawned child = spawn_writer(
      [&](const WriteFn& write) { work([&](const std::string& bytes) { write(bytes.data(), bytes.size()); }); });
  const int fd = child.fd;
  const pid_t pid = child.pid;
  ChildResult result;
  bool eof = false;
  while (!eof) {
    if (progress) progress->heartbeat(waiting);
    double left = deadline_s - term.elapsed();
    if (left <= 0 || (term.stop() && !term.timed_out())) break;  // deadline, or Ctrl-C
    pollfd pfd{fd, POLLIN, 0};
    int rc = ::poll(&pfd, 1, static_cast<int>(std::min(left, 0.05) * 1000) + 1);
    if (rc < 0) break;
    if (rc == 0) continue;
    char buf[1 << 16];
    ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0) break;
    if (got == 0)
      eof = true;
    else
      result.output.append(buf, static_cast<std::size_t>(got));
  }
  ::close(fd);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.finished = eof && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return result;
}

}  // namespace vp
