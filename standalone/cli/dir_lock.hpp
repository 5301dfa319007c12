// One `cemcd run` per output folder. Two runs into the same --out (a study
// runner and a hand-started --resume, say) would interleave their series rows
// and overwrite each other's checkpoints; the second one is refused instead,
// before it changes anything in the folder.
//
// How: an exclusive flock(2) on DIR/.cemcd.lock, taken without waiting, with
// the holder's pid in the file. The file is removed when the run ends (so a
// finished folder holds only the run's outputs); a run killed outright leaves
// it behind unlocked, and the next run takes it. A lock taken on a file that
// another run removed meanwhile is dropped and taken again on the new file.
#pragma once

#include <filesystem>

namespace cemcd::cli {

class DirLock {
 public:
  // Throws InputError("--out", "... in use by another cemcd run (pid N) ...")
  // if another process holds the folder's lock. Where the file system has no
  // flock, the run goes on unlocked.
  explicit DirLock(const std::filesystem::path& dir);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

  static constexpr const char* kFileName = ".cemcd.lock";

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace cemcd::cli
