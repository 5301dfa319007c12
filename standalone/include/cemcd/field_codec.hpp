// Any value to bytes and back through its list of fields: a struct is
// written as the fields its fields(archive, value) overload names, in that
// order, so that no padding and no layout reaches the bytes. Numbers, bools,
// enums (their underlying type), arrays, strings (u64 length, bytes),
// optionals (a bool, then the value) and vectors (u64 count, elements) are
// handled here. fields() overloads live in the namespace of their struct
// (found by argument-dependent lookup) and may read archive.version() to
// skip a field that an older format lacks. Bytes only, no I/O.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "cemcd/byte_codec.hpp"

namespace cemcd {

namespace codec_detail {
template <class T> struct is_vector : std::false_type {};
template <class T> struct is_vector<std::vector<T>> : std::true_type {};
template <class T> struct is_optional : std::false_type {};
template <class T> struct is_optional<std::optional<T>> : std::true_type {};
}  // namespace codec_detail

class FieldWriter {
 public:
  explicit FieldWriter(std::uint32_t version) : version_(version) {}
  std::uint32_t version() const { return version_; }
  ByteWriter& writer() { return w_; }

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
    } else if constexpr (codec_detail::is_optional<T>::value) {
      w_.put_bool(v.has_value());
      if (v) (*this)(*v);
    } else if constexpr (codec_detail::is_vector<T>::value) {
      using E = typename T::value_type;
      if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
        w_.put_numbers(v);
      } else {
        w_.put<std::uint64_t>(v.size());
        for (const E& e : v) (*this)(e);
      }
    } else {
      fields(*this, const_cast<T&>(v));  // fields() only reads through a FieldWriter
    }
  }

 private:
  ByteWriter w_;
  std::uint32_t version_;
};

class FieldReader {
 public:
  FieldReader(ByteReader& r, std::uint32_t version) : r_(r), version_(version) {}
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
    } else if constexpr (codec_detail::is_optional<T>::value) {
      if (r_.get_bool()) {
        v.emplace();
        (*this)(*v);
      } else {
        v.reset();
      }
    } else if constexpr (codec_detail::is_vector<T>::value) {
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

}  // namespace cemcd
