// Child processes, the one place vpbench forks: work run in a forked child
// for libraries that may crash on hostile input (assimp on a malformed mesh,
// CBC, Ipopt), whose crash becomes an answer of the parent, never its end;
// and commands (a campaign's `vpbench solve` runs, the tour stage, gnuplot)
// run in their own process group with a deadline, their output to a log.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vp {

using WriteFn = std::function<void(const void*, std::size_t)>;
using ChildWork = std::function<void(const WriteFn& write)>;

// Forks a child that calls work(write) and exits 0 (1 when work throws or a
// write fails); the parent gets the child's pid and the read end of the
// pipe it writes to. stdio's buffers are flushed first, so that the child
// never writes the parent's pending output a second time (a library that
// flushes stdout in the child, as Ipopt does, repeated `vpbench demo > log`'s
// table header).
struct Spawned {
  int pid = -1;
  int fd = -1;
};
Spawned spawn_writer(const ChildWork& work);

struct IsolatedResult {
  std::string output;     // every byte the child wrote
  bool finished = false;  // the child returned from `work` and exited 0
  int signal = 0;         // the signal that ended it, 0 if none
};

// Calls work(write) in a child; `write` sends bytes to the parent. The
// parent waits for the child's end (no deadline: callers bound the input).
IsolatedResult run_isolated(const ChildWork& work);

// A command: args[0] is a path, or a name looked up in PATH when it holds no
// '/'. Its stdin is /dev/null; stdout and stderr go to `log` (appended to
// with `append`), relative to `cwd` when that is set.
struct Command {
  std::vector<std::string> args;
  std::string log = "/dev/null";
  bool append = false;
  std::string cwd;
};

// Starts the command in a process group of its own (its pid is the group id),
// which is killed when this process dies: a killed campaign leaves no orphan.
// Exit status 127: the program could not be started; 126: no such cwd.
int spawn_command(const Command& cmd);

struct CommandExit {
  int wstatus = 0;         // as waitpid reports it
  bool timed_out = false;  // killed (the whole group) at the deadline
  double seconds = 0;
  // The exit code, or -1 when a signal ended the command.
  int code() const;
};

// Runs the command to its end, or kills its group `deadline_s` seconds after
// the start (no deadline when deadline_s <= 0).
CommandExit run_command(const Command& cmd, double deadline_s);

// Resident memory (MB) of every process of a process group, from /proc.
double group_rss_mb(int pgid);

// A process's scheduler state ('R' running, 'S' sleeping, 'D' in the disk,
// 'Z' ended, ...) and the CPU time of all its threads in clock ticks, from
// /proc/<pid>/stat; nullopt when it is gone.
struct ProcessState {
  char state = '?';
  long long cpu_ticks = 0;
};
std::optional<ProcessState> process_state(int pid);

}  // namespace vp
