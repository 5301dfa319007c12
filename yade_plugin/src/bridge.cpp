#include "bridge.hpp"

#include <cstring>
#include <stdexcept>

#include "cemcd/crc64.hpp"
#include "cemcd/state_codec.hpp"

namespace cemcd::yade_bridge {
namespace {

// Version 3: the core's state codec (cemcd/state_codec.hpp) as hex, then "~"
// and the CRC-64 of everything before it, 16 hex digits. Versions 1 and 2
// copied the structs raw and are refused (see decode).
constexpr const char* kMagic = "cemcd-yade-3:";
constexpr std::size_t kCrcText = 17;  // "~" and 16 hex digits
constexpr std::uint32_t kByteOrder = 0x01020304u;
constexpr const char* kHex = "0123456789abcdef";

// The snapshot's fields after the state codec's version and the byte order.
template <class A>
void snapshot_fields(A& a, EngineSnapshot& e) {
  a(e.state); a(e.stage_active); a(e.spec); a(e.progress); a(e.protocol); a(e.laws); a(e.ref_height);
  a(e.ref_x_shift);
}

// The CRC, checked before anything is read: the text without it.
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

std::string from_hex(const std::string& text, std::size_t begin) {
  if ((text.size() - begin) % 2 != 0) throw std::runtime_error("cemcd engine state: odd number of hex digits");
  auto nib = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    throw std::runtime_error("cemcd engine state: bad character");
  };
  std::string bytes((text.size() - begin) / 2, '\0');
  for (std::size_t k = 0; k < bytes.size(); ++k)
    bytes[k] = static_cast<char>(nib(text[begin + 2 * k]) * 16 + nib(text[begin + 2 * k + 1]));
  return bytes;
}

}  // namespace

std::string encode(const EngineSnapshot& s) {
  FieldWriter w(kStateVersion);
  w.writer().put(kStateVersion);
  w.writer().put(kByteOrder);
  snapshot_fields(w, const_cast<EngineSnapshot&>(s));  // only read through a FieldWriter
  const std::string& bytes = w.writer().bytes();
  std::string out = kMagic;
  out.reserve(out.size() + 2 * bytes.size() + kCrcText);
  for (unsigned char c : bytes) {
    out.push_back(kHex[c >> 4]);
    out.push_back(kHex[c & 15]);
  }
  const std::uint64_t crc = crc64(out.data(), out.size());
  out.push_back('~');
  for (int k = 15; k >= 0; --k) out.push_back(kHex[(crc >> (4 * k)) & 15]);
  return out;
}

EngineSnapshot decode(const std::string& saved) {
  const std::size_t magic = std::strlen(kMagic);
  for (const char* raw : {"cemcd-yade-1:", "cemcd-yade-2:"})
    if (saved.compare(0, magic, raw) == 0)
      throw std::runtime_error(std::string("cemcd engine state: format ") + raw[11] +
                               " (a raw copy of an older plugin's structs) is no longer read; load the scene with "
                               "the plugin that saved it, or rebuild it from its script");
  if (saved.compare(0, magic, kMagic) != 0)
    throw std::runtime_error("cemcd engine state: not written by the cemcd plugin");
  const std::string bytes = from_hex(checked_text(saved), magic);
  EngineSnapshot s;
  try {
    ByteReader head(bytes, 0, bytes.size());
    const auto version = head.get<std::uint32_t>();
    if (version < kOldestStateVersion || version > kStateVersion)
      throw std::runtime_error("state format version " + std::to_string(version) + ", this plugin reads " +
                               std::to_string(kOldestStateVersion) + " to " + std::to_string(kStateVersion));
    if (head.get<std::uint32_t>() != kByteOrder) throw std::runtime_error("saved on a machine of another byte order");
    ByteReader body(bytes, 8, bytes.size());
    FieldReader r(body, version);
    snapshot_fields(r, s);
    if (!body.at_end()) throw std::runtime_error("trailing bytes");
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cemcd engine state: damaged (") + e.what() + ")");
  }
  try {
    check_world_state(s.state);  // what World(WorldState) would refuse, said here
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cemcd engine state: inconsistent (") + e.what() + ")");
  }
  return s;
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
