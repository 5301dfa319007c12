// Interval::text: the bounds as a message quotes them.
#include "cemcd/interval.hpp"

#include <charconv>

namespace cemcd {
namespace {

// Shortest text that reads back to the same double (0 -> "0", 64 -> "64").
std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::string Interval::text() const {
  if (min && max)
    return std::string("in ") + (min_exclusive ? "(" : "[") + shortest(*min) + ", " + shortest(*max) +
           (max_exclusive ? ")" : "]");
  if (min) return std::string(min_exclusive ? "> " : ">= ") + shortest(*min);
  if (max) return std::string(max_exclusive ? "< " : "<= ") + shortest(*max);
  return "";
}

}  // namespace cemcd
