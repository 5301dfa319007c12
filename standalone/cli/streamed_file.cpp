#include "streamed_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace cemcd::cli {
namespace fs = std::filesystem;

StreamedFile::StreamedFile(fs::path final_path, std::ios::openmode mode)
    : final_(std::move(final_path)), temp_(final_.string() + ".tmp"), file_(std::make_unique<CheckedFile>()) {
  if (!file_->open(temp_, std::ios::binary | mode))
    throw std::runtime_error(fmt::format("cannot write {} ({})", temp_.string(), std::strerror(errno)));
}

StreamedFile StreamedFile::create(fs::path final_path, const std::string& header) {
  StreamedFile f(std::move(final_path), std::ios::out | std::ios::trunc);
  f.stream() << header << '\n';
  return f;
}

StreamedFile StreamedFile::resume(fs::path final_path, std::uint64_t bytes) {
  const fs::path temp = final_path.string() + ".tmp";
  std::error_code ec;
  if (!fs::exists(temp, ec) && fs::exists(final_path, ec)) {
    fs::rename(final_path, temp, ec);
    if (ec)
      throw std::runtime_error(fmt::format("cannot rename {} to {} ({})", final_path.string(), temp.string(),
                                           ec.message()));
  }
  const std::uintmax_t size = fs::file_size(temp, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot resume {}: {}", temp.string(), ec.message()));
  if (size < bytes)
    throw std::runtime_error(fmt::format("cannot resume {}: {} bytes, the checkpoint recorded {}", temp.string(),
                                         size, bytes));
  fs::resize_file(temp, bytes, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot cut back {}: {}", temp.string(), ec.message()));
  StreamedFile f(std::move(final_path), std::ios::in | std::ios::out);  // "r+": keeps the content
  f.stream().seekp(0, std::ios::end);
  return f;
}

StreamedFile::~StreamedFile() {
  if (file_ && file_->buf.is_open()) file_->buf.close();
}

std::uint64_t StreamedFile::flush() {
  std::ostream& out = file_->stream;
  out.flush();
  if (!out) throw std::runtime_error(fmt::format("cannot write {} ({})", temp_.string(), file_->reason()));
  const auto pos = out.tellp();
  if (pos < 0) throw std::runtime_error(fmt::format("cannot tell the size of {}", temp_.string()));
  return static_cast<std::uint64_t>(pos);
}

void StreamedFile::commit() {
  std::ostream& out = file_->stream;
  out.flush();
  const bool closed = file_->buf.close() != nullptr;
  if (!out || !closed)
    throw std::runtime_error(fmt::format("cannot write {} ({})", temp_.string(), file_->reason()));
  std::error_code ec;
  fs::rename(temp_, final_, ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot rename {} to {} ({})", temp_.string(), final_.string(),
                                         ec.message()));
  committed_ = true;
}

}  // namespace cemcd::cli
