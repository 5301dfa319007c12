#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>
#include <type_traits>

#include <fmt/format.h>

#include "binary_io.hpp"
#include "cemcd/crc64.hpp"
#include "cemcd/solver_settings.hpp"

namespace cemcd::cli {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'C', 'E', 'M', 'C', 'D', 'C', 'K', '2'};
constexpr char kMagicBeforeCrc[8] = {'C', 'E', 'M', 'C', 'D', 'C', 'K', 'P'};  // still read, unverified
constexpr char kTrailer[8] = {'C', 'K', 'P', 'T', '.', 'E', 'N', 'D'};
constexpr std::uint32_t kByteOrder = 0x01020304u;
constexpr std::size_t kHeaderBytes = sizeof kMagic + 4 + 4 + 8 + 8;
constexpr std::size_t kCrcBytes = 8;

// Every saved struct is listed field by field below, once, for writing and
// reading alike. The sizes guard against a field added to a core struct and
// forgotten here: when one fails, add the field to its fields() and bump
// kCheckpointVersion.
#if defined(__x86_64__) || defined(__aarch64__)
static_assert(sizeof(Vec2) == 16);
static_assert(sizeof(Wall) == 48);
static_assert(sizeof(ContactLaw) == 32);
static_assert(sizeof(BondKinetics) == 24);
static_assert(sizeof(SolverSettings) == 104);
static_assert(sizeof(SolverBody) == 56);
static_assert(sizeof(ExternalLoad) == 32);
static_assert(sizeof(Disks) == 8 * sizeof(std::vector<double>));
static_assert(sizeof(Contact) == 64);
static_assert(sizeof(Counters) == 64);
static_assert(sizeof(StageProgress) == 144);
static_assert(sizeof(ProtocolState) == 16);
static_assert(sizeof(ShearSample) == 40);
static_assert(sizeof(BondBreak) == 32);
static_assert(sizeof(BreakTally) == 8 * kBreakCauses);
static_assert(sizeof(ShearBreak) == 8);
#endif

template <class T> struct is_vector : std::false_type {};
template <class T> struct is_vector<std::vector<T>> : std::true_type {};
template <class T> struct is_optional : std::false_type {};
template <class T> struct is_optional<std::optional<T>> : std::true_type {};

// --- the fields of each saved struct ---
template <class A> void fields(A& a, Vec2& v) { a(v.x); a(v.y); }
template <class A> void fields(A& a, Wall& w) {
  a(w.present); a(w.y); a(w.x_shift); a(w.mode); a(w.sigma); a(w.mass);
}
template <class A> void fields(A& a, ContactLaw& l) { a(l.h); a(l.sigma_a); a(l.mu_s); a(l.mu_r); }
template <class A> void fields(A& a, BondKinetics& k) {
  a(k.delta_c); a(k.omega); a(k.creation);
  if (a.version() >= 7) a(k.rupture);  // versions 4-6: displacement
}
// The solver's settings, in the table's order (cemcd/solver_settings.hpp:
// each entry names the version that first holds it; older versions read
// as the default).
template <class A> void fields(A& a, SolverSettings& s) {
  for (const SolverSettingSpec& spec : solver_setting_specs()) {
    if (a.version() < spec.since) continue;
    switch (spec.type) {
      case SolverSettingSpec::Type::Number: a(s.*spec.number); break;
      case SolverSettingSpec::Type::Integer: a(s.*spec.integer); break;
      case SolverSettingSpec::Type::Method: a(s.method); break;
    }
  }
}
template <class A> void fields(A& a, SolverBody& b) {
  a(b.vx); a(b.vy); a(b.w); a(b.imx); a(b.imy); a(b.iI); a(b.r);
}
template <class A> void fields(A& a, ExternalLoad& l) { a(l.body); a(l.fx); a(l.fy); a(l.torque); }
template <class A> void fields(A& a, Disks& d) {
  a(d.id); a(d.x); a(d.y); a(d.theta); a(d.r); a(d.flags); a(d.solver); a(d.loads);
}
template <class A> void fields(A& a, Contact& c) {
  a(c.i); a(c.j); a(c.shift); a(c.bonded); a(c.anchor); a(c.gap0); a(c.impulse); a(c.point_b); a(c.ref_a);
  a(c.creep_t); a(c.creep_r);
}
template <class A> void fields(A& a, Counters& c) {
  a(c.step); a(c.time); a(c.drift); a(c.rebuilds); a(c.bonds_formed); a(c.bonds_broken);
  a(c.unconverged_steps); a(c.next_reorder);
}
template <class A> void fields(A& a, BondBreak& b) { a(b.x); a(b.y); a(b.nx); a(b.ny); a(b.cause); }
template <class A> void fields(A& a, WorldState& s) {
  a(s.gravity); a(s.density); a(s.periodic); a(s.width); a(s.bottom); a(s.top); a(s.bonded_law);
  a(s.unbonded_law); a(s.kinetics); a(s.solver); a(s.disks); a(s.contacts); a(s.counters);
  if (a.version() >= 10) a(s.last_breaks);  // versions 4-9: none
}
template <class A> void fields(A& a, StageProgress& p) {
  a(p.kind); a(p.steps); a(p.time0); a(p.dt); a(p.sigma_wall); a(p.v_ref); a(p.ke0); a(p.calm_steps);
  a(p.done); a(p.timed_out); a(p.height0); a(p.x_shift0); a(p.v_wall); a(p.attached); a(p.x_start);
  a(p.y_start);
}
template <class A> void fields(A& a, ProtocolState& p) {
  a(p.test_started); a(p.creep_saved); a(p.creep_correction);
}
template <class A> void fields(A& a, ShearSample& s) { a(s.gamma); a(s.eps_p); a(s.eps_q); a(s.p_star); a(s.q_star); }
template <class A> void fields(A& a, StepTally& t) {
  a(t.steps); a(t.unconverged_steps); a(t.max_iterations); a(t.sum_iterations);
}
template <class A> void fields(A& a, LastStep& l) {
  a(l.iterations); a(l.residual_qm); a(l.residual_max); a(l.converged); a(l.wall_force_y);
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

class Saver {
 public:
  template <class T>
  void operator()(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      w_.put_bool(v);
    } else if constexpr (std::is_enum_v<T>) {
      w_.put(static_cast<std::underlying_type_t<T>>(v));
    } else if constexpr (std::is_arithmetic_v<T>) {
      w_.put(v);
    } else if constexpr (std::is_array_v<T>) {
      for (const auto& e : v) (*this)(e);
    } else if constexpr (std::is_same_v<T, std::string>) {
      w_.put_string(v);
    } else if constexpr (is_optional<T>::value) {
      w_.put_bool(v.has_value());
      if (v) (*this)(*v);
    } else if constexpr (is_vector<T>::value) {
      using E = typename T::value_type;
      if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
        w_.put_numbers(v);
      } else {
        w_.put<std::uint64_t>(v.size());
        for (const E& e : v) (*this)(e);
      }
    } else {
      fields(*this, const_cast<T&>(v));  // fields() only reads through a Saver
    }
  }
  explicit Saver(std::uint32_t version) : version_(version) {}
  ByteWriter& writer() { return w_; }
  std::uint32_t version() const { return version_; }

 private:
  ByteWriter w_;
  std::uint32_t version_;
};

class Loader {
 public:
  Loader(ByteReader& r, std::uint32_t version) : r_(r), version_(version) {}
  std::uint32_t version() const { return version_; }
  template <class T>
  void operator()(T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      v = r_.get_bool();
    } else if constexpr (std::is_enum_v<T>) {
      v = static_cast<T>(r_.get<std::underlying_type_t<T>>());
    } else if constexpr (std::is_arithmetic_v<T>) {
      v = r_.get<T>();
    } else if constexpr (std::is_array_v<T>) {
      for (auto& e : v) (*this)(e);
    } else if constexpr (std::is_same_v<T, std::string>) {
      v = r_.get_string();
    } else if constexpr (is_optional<T>::value) {
      if (r_.get_bool()) {
        v.emplace();
        (*this)(*v);
      } else {
        v.reset();
      }
    } else if constexpr (is_vector<T>::value) {
      using E = typename T::value_type;
      if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
        v = r_.get_numbers<E>();
      } else {
        v.assign(r_.count(1), E{});
        for (E& e : v) (*this)(e);
      }
    } else {
      fields(*this, v);
    }
  }

 private:
  ByteReader& r_;
  std::uint32_t version_;
};

}  // namespace

std::uint32_t oldest_version_for(const SolverSettings& solver) {
  // Version 7 holds every setting up to warm_start's; a later setting at its
  // default needs no newer version.
  std::uint32_t version = kVersionWithoutWarmStart;
  for (const SolverSettingSpec& spec : solver_setting_specs())
    if (spec.since > version && !solver_setting_is_default(solver, spec)) version = spec.since;
  return version;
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
  const bool breaks = !world.last_breaks.empty() || book.stage_breaks.total() != 0 || !book.shear_breaks.empty() ||
                      !book.shear_start_fabric.empty();
  return breaks ? kCheckpointVersion : oldest_version_for(world.solver);
}

std::string encode_checkpoint(std::uint64_t hash, const WorldState& world, const RunBook& book) {
  // The oldest version that holds the state (checkpoint.hpp: kVersionWithoutWarmStart).
  const std::uint32_t version = oldest_version_for(world, book);
  Saver payload(version);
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
    Loader load(body, version);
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
