// CRC-64/XZ (ECMA-182 polynomial, reflected, as in xz and Go's crc64.ECMA):
// the checksum of checkpoint.bin and of the YADE plugin's saved state. It
// detects every error of up to 3 bits and every burst of up to 64 bits, and
// any other damage but for a chance of 2^-64. Pure computation, no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace cemcd {

namespace detail {
inline constexpr std::array<std::uint64_t, 256> crc64_table() {
  std::array<std::uint64_t, 256> t{};
  for (std::uint64_t b = 0; b < 256; ++b) {
    std::uint64_t c = b;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0xC96C5795D7870F42ull : c >> 1;
    t[b] = c;
  }
  return t;
}
inline constexpr std::array<std::uint64_t, 256> kCrc64Table = crc64_table();
}  // namespace detail

// `crc` continues an earlier call over the bytes before these (0 to start).
inline std::uint64_t crc64(const void* data, std::size_t n, std::uint64_t crc = 0) {
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t k = 0; k < n; ++k) crc = detail::kCrc64Table[(crc ^ p[k]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

}  // namespace cemcd
