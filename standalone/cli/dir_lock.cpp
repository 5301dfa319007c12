#include "dir_lock.hpp"

#include <cerrno>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "cemcd/types.hpp"

namespace cemcd::cli {
namespace {

std::string holder_pid(int fd) {
  char buf[32] = {};
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  std::string pid(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.empty() ? "?" : pid;
}

// Whether fd is still the file at `path` (not removed by the run that held it).
bool is_current(int fd, const std::filesystem::path& path) {
  struct stat by_fd {}, by_path {};
  if (fstat(fd, &by_fd) != 0 || stat(path.c_str(), &by_path) != 0) return false;
  return by_fd.st_dev == by_path.st_dev && by_fd.st_ino == by_path.st_ino;
}

}  // namespace

DirLock::DirLock(const std::filesystem::path& dir) : file_(dir / kFileName) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    fd_ = open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) return;  // a folder we cannot write to fails at its first output, with its own message
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        const std::string pid = holder_pid(fd_);
        close(fd_);
        fd_ = -1;
        throw InputError("--out", fmt::format("'{}' is in use by another cemcd run (pid {}); wait for it to end "
                                              "or stop it (kill -TERM {}: it writes a checkpoint), then run again",
                                              dir.string(), pid, pid));
      }
      close(fd_);  // no flock here (ENOLCK, EOPNOTSUPP): unlocked
      fd_ = -1;
      return;
    }
    if (is_current(fd_, file_)) {
      const std::string pid = std::to_string(getpid()) + "\n";
      if (ftruncate(fd_, 0) == 0 && pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
        // the pid is only for the message of a second run
      }
      return;
    }
    close(fd_);  // locked a file its holder removed as it ended: take the new one
    fd_ = -1;
  }
}

DirLock::~DirLock() {
  if (fd_ < 0) return;
  unlink(file_.c_str());  // while still holding it: a run that opened it before sees it removed and retries
  close(fd_);
}

}  // namespace cemcd::cli
