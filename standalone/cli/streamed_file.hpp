// A file written row by row during a run (series.csv, profile.csv): it lives
// under "NAME.tmp" while the run goes on and is renamed to NAME at the end.
// At each checkpoint it is flushed and its size recorded; a resumed run
// reopens it, cuts it back to that size (rows written after the checkpoint
// are written again) and appends. Unlike AtomicFile, the temporary is kept
// when the run stops early (killed, failed, --stop-after-steps): it is what
// --resume continues.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "checked_stream.hpp"

namespace cemcd::cli {

class StreamedFile {
 public:
  // Fresh: creates (truncates) NAME.tmp and writes `header` (with its newline).
  static StreamedFile create(std::filesystem::path final_path, const std::string& header);
  // Resumed: NAME.tmp cut back to `bytes` (NAME.tmp missing but NAME present,
  // as after a run stopped while renaming its results: NAME is taken back).
  // Throws std::runtime_error if neither exists or the file is shorter.
  static StreamedFile resume(std::filesystem::path final_path, std::uint64_t bytes);

  StreamedFile(StreamedFile&&) = default;
  ~StreamedFile();

  std::ostream& stream() { return file_->stream; }
  // Flushes and returns the bytes written so far.
  std::uint64_t flush();
  // Flush, close and rename into place; throws std::runtime_error on failure.
  void commit();
  const std::filesystem::path& final_path() const { return final_; }

 private:
  StreamedFile(std::filesystem::path final_path, std::ios::openmode mode);
  std::filesystem::path final_, temp_;
  std::unique_ptr<CheckedFile> file_;
  bool committed_ = false;
};

}  // namespace cemcd::cli
