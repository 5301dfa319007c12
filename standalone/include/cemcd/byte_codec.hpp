// Plain values into a byte string and back, one by one (no struct padding
// ends up in the bytes), bounds-checked on reading: the ground of the state
// codec (state_codec.hpp) and of the benchmark states. Bytes only, no I/O.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cemcd {

// Host byte order is written as is; the header's byte-order tag rejects a
// file from a machine of the other order.
class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_arithmetic_v<T>, "put() writes numbers; write structs field by field");
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void put_bool(bool v) { put<std::uint8_t>(v ? 1 : 0); }
  void put_bytes(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    out_.append(s);
  }
  // A vector of numbers: count, then the elements.
  template <class T>
  void put_numbers(const std::vector<T>& v) {
    static_assert(std::is_arithmetic_v<T>);
    put<std::uint64_t>(v.size());
    if (!v.empty()) put_bytes(v.data(), v.size() * sizeof(T));
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class ByteReader {
 public:
  ByteReader(const std::string& bytes, std::size_t begin, std::size_t end) : b_(bytes), pos_(begin), end_(end) {}

  template <class T>
  T get() {
    static_assert(std::is_arithmetic_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  bool get_bool() {
    const std::uint8_t v = get<std::uint8_t>();
    if (v > 1) throw std::runtime_error("a boolean is neither 0 nor 1");
    return v == 1;
  }
  std::string get_string() {
    const std::uint64_t n = count(1);
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  std::vector<T> get_numbers() {
    const std::uint64_t n = count(sizeof(T));
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), b_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  // A count of elements of at least `element_bytes` each that must fit in what is left.
  std::uint64_t count(std::size_t element_bytes) {
    const std::uint64_t n = get<std::uint64_t>();
    if (element_bytes && n > (end_ - pos_) / element_bytes) throw std::runtime_error("a size exceeds the file");
    return n;
  }
  bool at_end() const { return pos_ == end_; }

 private:
  void need(std::size_t n) const {
    if (end_ - pos_ < n) throw std::runtime_error("the file ends early");
  }
  const std::string& b_;
  std::size_t pos_, end_;
};

}  // namespace cemcd
