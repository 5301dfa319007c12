#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "cemcd/crc64.hpp"
#include "cemcd/state_codec.hpp"

// In the namespace of ShearSample and LastStep, where the field archive looks
// for them.
namespace cemcd {
template <class A> void fields(A& a, ShearSample& s) { a(s.gamma); a(s.eps_p); a(s.eps_q); a(s.p_star); a(s.q_star); }
template <class A> void fields(A& a, LastStep& l) {
  a(l.iterations); a(l.residual_qm); a(l.residual_max); a(l.converged); a(l.wall_force_y);
}
}  // namespace cemcd

namespace cemcd::cli {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'C', 'E', 'M', 'C', 'D', 'C', 'K', '2'};
constexpr char kMagicBeforeCrc[8] = {'C', 'E', 'M', 'C', 'D', 'C', 'K', 'P'};  // still read, unverified
constexpr char kTrailer[8] = {'C', 'K', 'P', 'T', '.', 'E', 'N', 'D'};
constexpr std::uint32_t kByteOrder = 0x01020304u;
constexpr std::size_t kHeaderBytes = sizeof kMagic + 4 + 4 + 8 + 8;
constexpr std::size_t kCrcBytes = 8;

}  // namespace

// The run's bookkeeping, field by field (the world's state is the core's:
// cemcd/state_codec.hpp). The sizes guard against a field added to a struct
// and forgotten here: when one fails, add the field to its fields() and bump
// kCheckpointVersion. Outside the anonymous namespace: the field archive
// finds them by argument-dependent lookup, which skips it.
#if defined(__x86_64__) || defined(__aarch64__)
static_assert(sizeof(ShearSample) == 40);
static_assert(sizeof(BreakTally) == 8 * kBreakCauses);
static_assert(sizeof(ShearBreak) == 8);
#endif

template <class A> void fields(A& a, StepTally& t) {
  a(t.steps); a(t.unconverged_steps); a(t.max_iterations); a(t.sum_iterations);
}
template <class A> void fields(A& a, VtkFrame& f) { a(f.step); a(f.time_s); }
template <class A> void fields(A& a, BreakTally& t) { a(t.by_cause); }
template <class A> void fields(A& a, ShearBreak& b) { a(b.height); a(b.cause); }
template <class A> void fields(A& a, RunBook& b) {
  a(b.stage_index); a(b.stage_begun); a(b.stage_steps_done); a(b.stage_time0_s);
  a(b.tally); a(b.warnings_printed); a(b.y_wall0_m); a(b.bonds_at_start); a(b.last);
  a(b.protocol); a(b.progress); a(b.next_row_k); a(b.next_profile_k); a(b.history);
  a(b.series_rows); a(b.profile_rows); a(b.series_bytes); a(b.profile_bytes); a(b.vtk_frames);
  a(b.stage_records);
  if (a.version() >= 10) {  // versions 4-9: no ruptures by cause, no start fabric
    a(b.stage_breaks); a(b.shear_breaks); a(b.shear_start_fabric);
  }
}

std::uint64_t case_hash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::uint32_t oldest_version_for(const WorldState& world, const RunBook& book) {
  const bool breaks = book.stage_breaks.total() != 0 || !book.shear_breaks.empty() || !book.shear_start_fabric.empty();
  const std::uint32_t v = oldest_state_version(world);
  return breaks ? std::max(v, kStateVersionWithBreaks) : v;
}

std::string encode_checkpoint(std::uint64_t hash, const WorldState& world, const RunBook& book) {
  // The oldest version that holds the state (checkpoint.hpp: kVersionWithoutWarmStart).
  const std::uint32_t version = oldest_version_for(world, book);
  FieldWriter payload(version);
  payload(world);
  payload(book);
  ByteWriter out;
  out.put_bytes(kMagic, sizeof kMagic);
  out.put(version);
  out.put(kByteOrder);
  out.put(hash);
  out.put<std::uint64_t>(payload.writer().bytes().size());
  out.bytes() += payload.writer().bytes();
  out.put_bytes(kTrailer, sizeof kTrailer);
  out.put(crc64(out.bytes().data(), out.bytes().size()));
  return std::move(out.bytes());
}

std::uint64_t checkpoint_content_hash(const std::string& bytes) {
  if (bytes.size() < sizeof kMagic + kCrcBytes || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return case_hash(bytes);  // a file from before the CRC: its bytes are that form already
  std::string before_crc(kMagicBeforeCrc, sizeof kMagicBeforeCrc);
  before_crc.append(bytes, sizeof kMagic, bytes.size() - sizeof kMagic - kCrcBytes);
  return case_hash(before_crc);
}

namespace {

// The CRC of a file with the present magic: checked before any field is read.
void check_crc(const std::string& bytes) {
  if (bytes.size() < kHeaderBytes + sizeof kTrailer + kCrcBytes)
    throw CheckpointError(fmt::format("the checkpoint is truncated ({} bytes, less than an empty one)", bytes.size()));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - kCrcBytes, kCrcBytes);
  const std::uint64_t computed = crc64(bytes.data(), bytes.size() - kCrcBytes);
  if (stored == computed) return;
  std::uint64_t payload = 0;
  std::memcpy(&payload, bytes.data() + kHeaderBytes - 8, 8);
  const std::size_t expected = kHeaderBytes + sizeof kTrailer + kCrcBytes;
  if (payload != bytes.size() - expected)
    throw CheckpointError(fmt::format("the checkpoint is truncated, extended or damaged ({} bytes, its header "
                                      "says {}; CRC-64 mismatch)",
                                      bytes.size(), payload <= bytes.size() ? std::to_string(payload + expected)
                                                                            : std::string("more")));
  throw CheckpointError(fmt::format("the checkpoint is damaged (CRC-64 {:016x} of its content, {:016x} "
                                    "recorded)",
                                    computed, stored));
}

}  // namespace

Checkpoint decode_checkpoint(const std::string& bytes) {
  const bool with_crc = bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0;
  const bool before_crc =
      bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagicBeforeCrc, sizeof kMagic) == 0;
  if (!with_crc && !before_crc) throw CheckpointError("not a cemcd checkpoint (no CEMCDCK2 header)");
  if (with_crc) check_crc(bytes);
  const std::size_t end = bytes.size() - (with_crc ? kCrcBytes : 0);  // the CRC is not part of the content
  if (end < kHeaderBytes + sizeof kTrailer) throw CheckpointError("the checkpoint is truncated");
  try {
    ByteReader head(bytes, sizeof kMagic, kHeaderBytes);
    const auto version = head.get<std::uint32_t>();
    if (version < kOldestReadable || version > kCheckpointVersion)
      throw CheckpointError(fmt::format("checkpoint format version {}, this cemcd reads versions {} to {}",
                                        version, kOldestReadable, kCheckpointVersion));
    if (head.get<std::uint32_t>() != kByteOrder)
      throw CheckpointError("the checkpoint was written on a machine of another byte order");
    Checkpoint c;
    c.verified = with_crc;
    c.case_hash = head.get<std::uint64_t>();
    const auto size = head.get<std::uint64_t>();
    if (size != end - kHeaderBytes - sizeof kTrailer ||
        std::memcmp(bytes.data() + kHeaderBytes + size, kTrailer, sizeof kTrailer) != 0)
      throw CheckpointError("the checkpoint is truncated or has trailing bytes");
    ByteReader body(bytes, kHeaderBytes, kHeaderBytes + size);
    FieldReader load(body, version);
    load(c.world);
    load(c.book);
    if (!body.at_end()) throw CheckpointError("the checkpoint holds more than its format (damaged?)");
    return c;
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError(fmt::format("damaged checkpoint ({})", e.what()));
  }
}

namespace {

// Writes all of `bytes` to `path` and flushes them to the disk; on failure
// removes what it wrote and throws with the system's reason (e.g. "No space
// left on device").
void write_durably(const fs::path& path, const std::string& bytes) {
  const auto fail = [&](const char* what, int err) {
    std::error_code ec;
    fs::remove(path, ec);
    throw std::runtime_error(fmt::format("cannot {} {} ({})", what, path.string(), std::strerror(err)));
  };
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("write", errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      fail("write", err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail("flush", err);
  }
  if (::close(fd) != 0) fail("write", errno);
}

// The rename of a file into `dir` reaches the disk (a crash after it keeps the new name).
void sync_folder(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the file itself is on the disk already
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_checkpoint(const fs::path& path, std::uint64_t hash, const WorldState& world, const RunBook& book) {
  const std::string bytes = encode_checkpoint(hash, world, book);
  const fs::path temp = path.string() + ".tmp";
  write_durably(temp, bytes);
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(temp, ec);
    throw std::runtime_error(fmt::format("cannot rename {} to {} ({})", temp.string(), path.string(), why));
  }
  sync_folder(path.parent_path());
}

Checkpoint read_checkpoint(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(fmt::format("cannot read {} ({})", path.string(), std::strerror(errno)));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw CheckpointError(fmt::format("cannot read {} (read error)", path.string()));
  return decode_checkpoint(s.str());
}

}  // namespace cemcd::cli
