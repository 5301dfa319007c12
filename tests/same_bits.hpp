// Bitwise equality of two arrays of plain data (determinism tests: the same
// computation must give the same bits, not merely close numbers).
#pragma once

#include <cstring>
#include <vector>

namespace cemcd::test {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace cemcd::test
