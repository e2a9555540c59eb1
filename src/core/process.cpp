#include "core/process.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <thread>

#include "core/error.hpp"

namespace vp {

Spawned spawn_writer(const ChildWork& work) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(nullptr);
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error("fork failed");
  }
  if (pid == 0) {
    ::close(fds[0]);
    auto write = [&](const void* data, std::size_t n) {
      const char* p = static_cast<const char*>(data);
      while (n > 0) {
        const ssize_t w = ::write(fds[1], p, n);
        if (w <= 0) ::_exit(1);
        p += w;
        n -= static_cast<std::size_t>(w);
      }
    };
    try {
      work(write);
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  return {pid, fds[0]};
}

IsolatedResult run_isolated(const ChildWork& work) {
  const Spawned child = spawn_writer(work);
  IsolatedResult r;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(child.fd, buf, sizeof buf);
    if (n > 0)
      r.output.append(buf, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR)
      break;
  }
  ::close(child.fd);
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.finished = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return r;
}

int spawn_command(const Command& cmd) {
  std::vector<std::string> args = cmd.args;
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  const bool search = cmd.args.at(0).find('/') == std::string::npos;
  // The log is opened here, so that a log that cannot be written is this
  // process's error, not an exit status of the command.
  const std::string log = cmd.cwd.empty() || cmd.log.front() == '/' ? cmd.log : cmd.cwd + "/" + cmd.log;
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | (cmd.append ? O_APPEND : O_TRUNC) | O_CLOEXEC, 0644);
  if (log_fd < 0) throw InputError(log, "", "cannot create the log file");
  const pid_t parent = ::getpid();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log_fd);
    throw std::runtime_error("fork failed");
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    if (!cmd.cwd.empty() && ::chdir(cmd.cwd.c_str()) != 0) ::_exit(126);
    const int nul = ::open("/dev/null", O_RDONLY);
    ::dup2(nul, 0);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    if (search)
      ::execvp(argv[0], argv.data());
    else
      ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(log_fd);
  ::setpgid(pid, pid);
  return pid;
}

int CommandExit::code() const { return WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1; }

CommandExit run_command(const Command& cmd, double deadline_s) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const pid_t pid = spawn_command(cmd);
  CommandExit e;
  for (;;) {
    const pid_t got = ::waitpid(pid, &e.wstatus, WNOHANG);
    if (got == pid || (got < 0 && errno != EINTR)) break;
    e.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (deadline_s > 0 && e.seconds > deadline_s && !e.timed_out) {
      ::kill(-pid, SIGKILL);
      e.timed_out = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(-pid, SIGKILL);  // what the command left running in its group goes with it
  e.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return e;
}

namespace {

// A process can end between readdir listing it and the read of its stat
// file, which then fails with ESRCH; read(2) makes a process that is gone
// read as empty (std::ifstream threw from underflow, which ended a whole
// campaign as an internal error).
std::string read_proc_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {};
  std::string s;
  char buf[512];
  for (ssize_t got; (got = ::read(fd, buf, sizeof buf)) > 0;) s.append(buf, static_cast<std::size_t>(got));
  ::close(fd);
  return s;
}

}  // namespace

// The fields of /proc/<pid>/stat after "pid (comm)": f[0] is field 3
// (state), f[2] field 5 (pgrp), f[11] and f[12] fields 14-15 (utime, stime),
// f[21] field 24 (rss in pages); empty when the process is gone.
static std::vector<std::string> stat_fields(const std::string& pid) {
  const std::string s = read_proc_file("/proc/" + pid + "/stat");
  std::vector<std::string> f;
  const auto close = s.rfind(')');
  if (close == std::string::npos) return f;
  std::size_t p = close + 2;
  while (p < s.size() && f.size() < 23) {
    const auto q = s.find(' ', p);
    f.push_back(s.substr(p, q - p));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return f;
}

double group_rss_mb(int pgid) {
  static const double page_mb = static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
  double total = 0;
  const std::unique_ptr<DIR, int (*)(DIR*)> d(::opendir("/proc"), ::closedir);
  if (!d) return 0;
  while (dirent* e = ::readdir(d.get())) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const std::vector<std::string> f = stat_fields(e->d_name);
    if (f.size() >= 22 && std::atol(f[2].c_str()) == pgid) total += std::atof(f[21].c_str()) * page_mb;
  }
  return total;
}

std::optional<ProcessState> process_state(int pid) {
  const std::vector<std::string> f = stat_fields(std::to_string(pid));
  if (f.size() < 13 || f[0].empty()) return std::nullopt;
  return ProcessState{f[0][0], std::atoll(f[11].c_str()) + std::atoll(f[12].c_str())};
}

}  // namespace vp
