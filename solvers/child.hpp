// Runs work in a forked child process under a wall-clock deadline. Used for
// library calls that cannot be interrupted (Ipopt's first factorisation, CBC's
// root node): the parent ends the child at the deadline, so the time limit
// holds whatever the library does, and a crash in it costs only that answer.
#pragma once
#include <functional>
#include <string>

#include "solvers/solver.hpp"

namespace vp {

struct ChildResult {
  std::string output;            // everything the child sent before it ended or was ended
  bool finished = false;         // the child returned from `work` and exited cleanly
  bool ended_by_parent = false;  // the deadline or an external stop came first
  std::string how;               // how an unfinished child ended: "exit 1", "signal 11 (Segmentation fault)", ...
  std::string retried_after;     // how a first child ended that died by itself (then run once more)
};

// Calls work(send) in a child; `send` streams bytes to the parent, which
// collects them until the child exits, `deadline_s` (Termination time) passes
// or an external stop. Partial output survives the child being ended. While
// it waits, the parent beats `progress`'s heartbeat (every 2 s, saying
// `waiting`), so that a run is never silent while a library works. A child
// that dies by itself before the deadline (a signal, an exit from an
// exception) is run once more, so that a transient failure of the process
// does not decide the answer; callers report `retried_after` as a warning.
// So is a child asleep for `stall_s` without any CPU time: deadlocked on a
// lock copied by the fork from another thread of this process.
ChildResult run_in_child(const Termination& term, double deadline_s,
                         const std::function<void(const std::function<void(const std::string&)>& send)>& work,
                         Progress* progress = nullptr, const std::string& waiting = {}, double stall_s = 10);

}  // namespace vp
