// Work run in a forked child process, for libraries that may crash on
// hostile input (assimp on a malformed mesh): the child writes its result to
// a pipe; a crash in it becomes an answer of the parent, never its end.
#pragma once
#include <functional>
#include <string>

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

}  // namespace vp
