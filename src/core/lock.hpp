// An advisory lock on a result folder (flock on DIR/.vpbench.lock), held for
// as long as the object lives: a whole campaign or a merge into the folder
// holds it exclusively, each single-run job of `compare --run ID` shared, so
// emitted jobs run side by side while a second campaign on the same folder
// is refused at once (docs/reliability.md, "The lock").
#pragma once
#include <string>

namespace vp {

class FolderLock {
 public:
  enum class Mode { Shared, Exclusive };
  // InputError (exit 2) at once, naming the holder's pid, when the lock is
  // held in a conflicting mode.
  FolderLock(const std::string& dir, Mode mode);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  // Is the folder held exclusively by another process right now?
  static bool busy(const std::string& dir);

 private:
  int fd_ = -1;
};

}  // namespace vp
