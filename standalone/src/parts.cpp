#include "parts.hpp"

namespace cemcd::detail {

void build_parts(const WorldState& s, const std::vector<Constraint>& cs, int n_parts, Parts& out) {
  const std::int64_t n = static_cast<std::int64_t>(s.disks.size());
  const std::int64_t P = n_parts;
  // Part of a solver body: disks by index range, the bottom wall first, the top wall last.
  auto part_of = [&](std::int64_t body) -> std::int64_t {
    if (body >= n) return body == n ? 0 : P - 1;
    return body * P / n;
  };
  const std::size_t nc = cs.size();
  out.n = n_parts;
  out.begin.assign(static_cast<std::size_t>(P) + 1, nc);
  out.inside.assign(nc, 0);
  out.separator.clear();
  // The contacts are sorted by their first disk i, so the parts of i are
  // non-decreasing along the list: the ranges are where they change.
  std::int64_t g = 0;
  out.begin[0] = 0;
  for (std::size_t idx = 0; idx < nc; ++idx) {
    const std::int64_t gi = part_of(s.contacts[idx].i);
    while (g < gi) out.begin[static_cast<std::size_t>(++g)] = idx;
    const Constraint& c = cs[idx];
    if (c.a < 0) continue;
    // Tested against the range's part g (not gi): were the list ever out of
    // order, a contact would only fall to the separator, never be swept by
    // the wrong thread.
    if (part_of(c.a) == g && part_of(c.b) == g) {
      out.inside[idx] = 1;
    } else {
      out.separator.push_back(static_cast<std::uint32_t>(idx));
    }
  }
}

}  // namespace cemcd::detail
