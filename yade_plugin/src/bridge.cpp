#include "bridge.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "cemcd/crc64.hpp"

namespace cemcd::yade_bridge {
namespace {

// Version 2 ends with "~" and the CRC-64 of everything before it, 16 hex
// digits; version 1 (no CRC) is still read.
constexpr const char* kMagic = "cemcd-yade-2:";
constexpr const char* kMagicBeforeCrc = "cemcd-yade-1:";
constexpr std::size_t kCrcText = 17;  // "~" and 16 hex digits
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The codec copies the plain-data structs (Contact, SolverBody, Wall, ...)
// byte for byte (same machine, same build), so fields added to them travel
// automatically; they must stay trivially copyable. The aggregates whose
// members it lists one by one (WorldState, Disks, StageProgress) have their
// sizes pinned, so that a member added there breaks this build instead of
// being silently not saved: update the codec and the sizes together.
template <class T>
constexpr bool plain = std::is_trivially_copyable_v<T>;
static_assert(plain<Vec2> && plain<ContactLaw> && plain<BondKinetics> && plain<SolverSettings> && plain<SolverBody> &&
              plain<ExternalLoad> && plain<Wall> && plain<Contact> && plain<Counters> && plain<StageSpec> &&
              plain<ProtocolState> && plain<ProtocolLaws> && plain<BondBreak>);
static_assert(sizeof(Disks) == 8 * 24, "cemcd::Disks changed: update yade_plugin/src/bridge.cpp");
static_assert(sizeof(WorldState) == 16 + 8 + 8 + 8 + 2 * sizeof(Wall) + 2 * sizeof(ContactLaw) + sizeof(BondKinetics) +
                                        sizeof(SolverSettings) + sizeof(Disks) + 24 + sizeof(Counters) + 24,
              "cemcd::WorldState changed: update yade_plugin/src/bridge.cpp");
static_assert(sizeof(StageProgress) == 144, "cemcd::StageProgress changed: update yade_plugin/src/bridge.cpp");

struct Writer {
  std::string bytes;
  template <class T>
  void pod(const T& v) {
    static_assert(plain<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(plain<T>);
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct Reader {
  const std::string& bytes;
  std::size_t at = 0;
  void need(std::size_t n) const {
    if (bytes.size() - at < n) throw std::runtime_error("cemcd engine state: truncated");
  }
  template <class T>
  void pod(T& v) {
    static_assert(plain<T>);
    need(sizeof(T));
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (bytes.size() - at) / sizeof(T)) throw std::runtime_error("cemcd engine state: bad vector size");
    v.resize(n);
    if (n) std::memcpy(v.data(), bytes.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
};

template <class IO, class S>
void disks_io(IO& io, S& d) {
  io.vec(d.id);
  io.vec(d.x);
  io.vec(d.y);
  io.vec(d.theta);
  io.vec(d.r);
  io.vec(d.flags);
  io.vec(d.solver);
  io.vec(d.loads);
}

template <class IO, class S>
void state_io(IO& io, S& s) {
  io.pod(s.gravity);
  io.pod(s.density);
  io.pod(s.periodic);
  io.pod(s.width);
  io.pod(s.bottom);
  io.pod(s.top);
  io.pod(s.bonded_law);
  io.pod(s.unbonded_law);
  io.pod(s.kinetics);
  io.pod(s.solver);
  disks_io(io, s.disks);
  io.vec(s.contacts);
  io.pod(s.counters);
  io.vec(s.last_breaks);
}

template <class IO, class P>
void progress_io(IO& io, P& p) {
  io.pod(p.kind);
  io.pod(p.steps);
  io.pod(p.time0);
  io.pod(p.dt);
  io.pod(p.sigma_wall);
  io.pod(p.v_ref);
  io.pod(p.ke0);
  io.pod(p.calm_steps);
  io.pod(p.done);
  io.pod(p.timed_out);
  io.pod(p.height0);
  io.pod(p.x_shift0);
  io.pod(p.v_wall);
  io.pod(p.attached);
  io.vec(p.x_start);
  io.vec(p.y_start);
}

template <class IO, class E>
void snapshot_io(IO& io, E& e) {
  state_io(io, e.state);
  io.pod(e.stage_active);
  io.pod(e.spec);
  progress_io(io, e.progress);
  io.pod(e.protocol);
  io.pod(e.laws);
  io.pod(e.ref_height);
  io.pod(e.ref_x_shift);
}

}  // namespace

// The byte layout of what encode() copies raw: a state saved by a plugin
// built from another core version is refused with a clear message instead of
// being misread.
std::string layout_signature() {
  return "c" + std::to_string(sizeof(Contact)) + "b" + std::to_string(sizeof(SolverBody)) + "w" +
         std::to_string(sizeof(Wall)) + "s" + std::to_string(sizeof(SolverSettings)) + "n" +
         std::to_string(sizeof(Counters)) + "l" + std::to_string(sizeof(ContactLaw)) + "k" +
         std::to_string(sizeof(BondKinetics)) + "p" + std::to_string(sizeof(StageSpec)) + "L" +
         std::to_string(sizeof(ProtocolLaws)) + "x" + std::to_string(sizeof(BondBreak)) + ":";
}

std::string encode(const EngineSnapshot& s) {
  Writer w;
  snapshot_io(w, s);
  static const char* hex = "0123456789abcdef";
  std::string out = std::string(kMagic) + layout_signature();
  out.reserve(out.size() + 2 * w.bytes.size() + kCrcText);
  for (unsigned char c : w.bytes) {
    out.push_back(hex[c >> 4]);
    out.push_back(hex[c & 15]);
  }
  const std::uint64_t crc = crc64(out.data(), out.size());
  out.push_back('~');
  for (int k = 15; k >= 0; --k) out.push_back(hex[(crc >> (4 * k)) & 15]);
  return out;
}

namespace {

// Version 2's CRC, checked before anything is read: the text without it.
std::string checked_text(const std::string& text) {
  if (text.size() < std::strlen(kMagic) + kCrcText || text[text.size() - kCrcText] != '~')
    throw std::runtime_error("cemcd engine state: truncated (no CRC-64 at its end)");
  std::uint64_t stored = 0;
  for (std::size_t k = text.size() - 16; k < text.size(); ++k) {
    const char c = text[k];
    const int v = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
    if (v < 0) throw std::runtime_error("cemcd engine state: damaged (bad character in its CRC-64)");
    stored = stored << 4 | static_cast<std::uint64_t>(v);
  }
  const std::size_t n = text.size() - kCrcText;
  if (crc64(text.data(), n) != stored)
    throw std::runtime_error("cemcd engine state: damaged or truncated (CRC-64 mismatch)");
  return text.substr(0, n);
}

}  // namespace

EngineSnapshot decode(const std::string& saved) {
  const std::size_t magic = std::strlen(kMagic);
  const bool with_crc = saved.compare(0, magic, kMagic) == 0;
  if (!with_crc && saved.compare(0, magic, kMagicBeforeCrc) != 0)
    throw std::runtime_error("cemcd engine state: not written by the cemcd plugin");
  const std::string text = with_crc ? checked_text(saved) : std::string(kMagic) + saved.substr(magic);
  const std::string head = std::string(kMagic) + layout_signature();
  const std::size_t m = head.size();
  if (text.compare(0, m, head) != 0 || (text.size() - m) % 2 != 0)
    throw std::runtime_error("cemcd engine state: written by a plugin built from another core version (layout " +
                             text.substr(std::strlen(kMagic), text.find(':', std::strlen(kMagic)) - std::strlen(kMagic)) +
                             ", this build " + layout_signature() + ")");
  auto nib = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    throw std::runtime_error("cemcd engine state: bad character");
  };
  std::string bytes((text.size() - m) / 2, '\0');
  for (std::size_t k = 0; k < bytes.size(); ++k)
    bytes[k] = static_cast<char>(nib(text[m + 2 * k]) * 16 + nib(text[m + 2 * k + 1]));
  EngineSnapshot s;
  Reader r{bytes};
  snapshot_io(r, s);
  if (r.at != bytes.size()) throw std::runtime_error("cemcd engine state: trailing bytes");
  try {
    check_world_state(s.state);  // what World(WorldState) would refuse, said here
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cemcd engine state: inconsistent (") + e.what() + ")");
  }
  return s;
}

Row observe(const World& world, double ref_height, double ref_x_shift, double stress_scale, double d_mean) {
  Row o;
  o.gamma = o.p_star = o.q_star = o.sxx = o.syy = o.sxy = o.syx = o.eps_p = o.eps_q = o.void_ratio = o.y_wall =
      o.x_wall = o.kappa = o.sigma_star = o.v_wall = o.wall_force_y = o.inertia_number = kNaN;
  if (const std::optional<SampleStress> st = sample_stress(world, stress_scale)) {
    o.sxx = st->sigma.xx;
    o.syy = st->sigma.yy;
    o.sxy = st->sigma.xy;
    o.syx = st->sigma.yx;
    o.void_ratio = st->void_ratio;
    o.p_star = st->p_star.value_or(kNaN);
    o.q_star = st->q_star.value_or(kNaN);
  }
  const std::optional<double> y_wall0 = ref_height > 0.0 ? std::optional<double>(ref_height) : std::nullopt;
  if (const std::optional<TopWallReading> w = read_top_wall(world, ref_x_shift, y_wall0, stress_scale, d_mean)) {
    o.x_wall = w->x_wall_m;
    o.v_wall = w->v_wall_m_s;
    o.wall_force_y = world.top_wall_force_y();
    o.sigma_star = w->sigma_star.value_or(kNaN);
    o.inertia_number = w->inertia_number.value_or(kNaN);
    o.y_wall = w->y_wall_m.value_or(kNaN);
    if (w->strain) {
      o.gamma = w->strain->gamma;
      o.eps_p = w->strain->eps_p;
      o.eps_q = w->strain->eps_q;
    }
  }
  const ContactCounts counts = count_contacts(world);
  o.n_contacts = counts.contacts;
  o.n_bonded = counts.bonded;
  if (counts.contacts > 0) o.kappa = counts.kappa;
  o.coordination = counts.coordination;
  o.kinetic_energy = world.kinetic_energy();
  return o;
}

ContactForces contact_forces(const ContactView& c, double ri, double rj) {
  ContactForces f;
  // t = perp(n) = (-ny, nx); force on j = fn n + ft t.
  f.fx = c.fn * c.n.x - c.ft * c.n.y;
  f.fy = c.fn * c.n.y + c.ft * c.n.x;
  // Lever arms: r_i n from i, -r_j n from j (a wall: 0); cross(a, b) = ax by - ay bx.
  const double fix = -f.fx, fiy = -f.fy;
  f.ti = ri * (c.n.x * fiy - c.n.y * fix) + c.m;
  f.tj = -rj * (c.n.x * f.fy - c.n.y * f.fx) - c.m;
  return f;
}

}  // namespace cemcd::yade_bridge
