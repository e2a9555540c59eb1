// Work run in a forked child process, for libraries that may crash on
// hostile input (assimp on a malformed mesh): the child writes its result to
// a pipe; a crash in it becomes an answer of the parent, never its end.
#pragma once
#include <functional>
#include <string>

namespace vp {

struct IsolatedResult {
  std::string output;     // every byte the child wrote
  bool finished = false;  // the child returned from `work` and exited 0
  int signal = 0;         // the signal that ended it, 0 if none
};

// Calls work(write) in a child; `write` sends bytes to the parent. The
// parent waits for the child's end (no deadline: callers bound the input).
IsolatedResult run_isolated(const std::function<void(const std::function<void(const void*, std::size_t)>& write)>& work);

}  // namespace vp
