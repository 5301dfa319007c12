// An output file stream that remembers why its first write failed (errno),
// so that a full disk is reported as "No space left on device" even when
// the failure happened rows before the flush that notices it.
#pragma once

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>

namespace cemcd::cli {

class CheckedFileBuf : public std::filebuf {
 public:
  int error() const { return error_; }  // errno of the first failed write; 0 if none failed

 protected:
  int_type overflow(int_type c) override {
    errno = 0;
    const int_type r = std::filebuf::overflow(c);
    if (traits_type::eq_int_type(r, traits_type::eof())) remember();  // also c = eof: a flush that failed
    return r;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    errno = 0;
    const std::streamsize r = std::filebuf::xsputn(s, n);
    if (r < n) remember();
    return r;
  }
  int sync() override {
    errno = 0;
    const int r = std::filebuf::sync();
    if (r != 0) remember();
    return r;
  }

 private:
  void remember() {
    if (!error_) error_ = errno ? errno : EIO;
  }
  int error_ = 0;
};

// The file and its stream together (the stream points at the buffer: not movable).
struct CheckedFile {
  CheckedFileBuf buf;
  std::ostream stream{&buf};
  // Opens `path` with `mode` (out added); false with errno set if it cannot.
  bool open(const std::filesystem::path& path, std::ios::openmode mode) {
    errno = 0;
    return buf.open(path, mode | std::ios::out) != nullptr;
  }
  // The reason of the first failure, for a message.
  std::string reason() const { return buf.error() ? std::strerror(buf.error()) : "write error"; }
};

}  // namespace cemcd::cli
