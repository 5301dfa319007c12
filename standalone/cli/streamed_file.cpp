#include "streamed_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace cemcd::cli {
namespace fs = std::filesystem;

StreamedFile::StreamedFile(fs::path final_path, std::ios::openmode mode)
    : final_(std::move(final_path)), temp_(final_.string() + ".tmp") {
  out_.open(temp_, std::ios::binary | mode);
  if (!out_) throw std::runtime_error(fmt::format("cannot write {} ({})", temp_.string(), std::strerror(errno)));
}

StreamedFile StreamedFile::create(fs::path final_path, const std::string& header) {
  StreamedFile f(std::move(final_path), std::ios::out | std::ios::trunc);
  f.out_ << header << '\n';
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
  f.out_.seekp(0, std::ios::end);
  return f;
}

StreamedFile::~StreamedFile() {
  if (out_.is_open()) out_.close();
}

std::uint64_t StreamedFile::flush() {
  out_.flush();
  if (!out_) throw std::runtime_error(fmt::format("cannot write {} (write error)", temp_.string()));
  const auto pos = out_.tellp();
  if (pos < 0) throw std::runtime_error(fmt::format("cannot tell the size of {}", temp_.string()));
  return static_cast<std::uint64_t>(pos);
}

void StreamedFile::commit() {
  out_.flush();
  out_.close();
  if (out_.fail()) throw std::runtime_error(fmt::format("cannot write {} (write error)", temp_.string()));
  std::error_code ec;
  fs::rename(temp_, final_, ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot rename {} to {} ({})", temp_.string(), final_.string(),
                                         ec.message()));
  committed_ = true;
}

}  // namespace cemcd::cli
