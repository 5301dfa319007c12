#include "detect.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "geometry.hpp"

namespace cemcd::detail {
namespace {

constexpr std::int64_t kRebuildsBetweenReorders = 64;

struct Grid {
  bool periodic = false;
  int nx = 1, ny = 1;
  double x0 = 0.0, y0 = 0.0;   // origin, m
  double cwx = 1.0, cwy = 1.0; // cell sizes, m
  std::vector<std::int32_t> start;  // nx*ny + 1
  std::vector<std::int32_t> items;  // disk indices by cell
  std::vector<std::int32_t> cell;   // cell of each disk

  int cx_of(double x) const {
    const int c = static_cast<int>(std::floor((x - x0) / cwx));
    return std::clamp(c, 0, nx - 1);
  }
  int cy_of(double y) const {
    const int c = static_cast<int>(std::floor((y - y0) / cwy));
    return std::clamp(c, 0, ny - 1);
  }
};

// Cells at least (largest diameter + margin) wide, so that neighbours are in
// the 3x3 stencil; capped at a few cells per disk when disks fly apart.
Grid build_grid(const WorldState& s, double margin) {
  const Disks& d = s.disks;
  const std::size_t n = d.size();
  Grid g;
  g.periodic = s.periodic;
  double rmax = 0.0, xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (std::size_t k = 0; k < n; ++k) {
    rmax = std::max(rmax, d.r[k]);
    const double x = s.periodic ? wrap_x(d.x[k], s.width) : d.x[k];
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, d.y[k]);
    ymax = std::max(ymax, d.y[k]);
  }
  if (n == 0) {
    xmin = xmax = ymin = ymax = 0.0;
  }
  double cell = 2.0 * rmax + margin;
  const double span_x = s.periodic ? s.width : (xmax - xmin);
  const double span_y = ymax - ymin;
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  for (;;) {
    const double nxd = s.periodic ? std::max(1.0, std::floor(span_x / cell))
                                  : std::max(1.0, std::ceil(span_x / cell) + 1.0);
    const double nyd = std::max(1.0, std::ceil(span_y / cell) + 1.0);
    if (nxd * nyd <= max_cells) {
      g.nx = static_cast<int>(nxd);
      g.ny = static_cast<int>(nyd);
      break;
    }
    cell *= 1.5;
  }
  g.x0 = s.periodic ? 0.0 : xmin;
  g.cwx = s.periodic ? s.width / g.nx : cell;
  g.y0 = ymin;
  g.cwy = cell;
  const std::size_t ncell = static_cast<std::size_t>(g.nx) * g.ny;
  g.start.assign(ncell + 1, 0);
  g.cell.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = s.periodic ? wrap_x(d.x[k], s.width) : d.x[k];
    const int c = g.cy_of(d.y[k]) * g.nx + g.cx_of(x);
    g.cell[k] = c;
    ++g.start[c + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) g.start[c + 1] += g.start[c];
  g.items.resize(n);
  std::vector<std::int32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t k = 0; k < n; ++k) g.items[fill[g.cell[k]]++] = static_cast<std::int32_t>(k);
  return g;
}

bool key_less(const Contact& a, const Contact& b) {
  if (a.i != b.i) return a.i < b.i;
  if (a.j != b.j) return a.j < b.j;
  return a.shift < b.shift;
}

// Renumber disks: new index k holds old disk order[k].
void permute_disks(WorldState& s, const std::vector<std::int32_t>& order) {
  Disks& d = s.disks;
  const std::size_t n = d.size();
  std::vector<std::int32_t> new_of_old(n);
  for (std::size_t k = 0; k < n; ++k) new_of_old[order[k]] = static_cast<std::int32_t>(k);
  auto apply = [&](auto& v) {
    auto copy = v;
    for (std::size_t k = 0; k < n; ++k) v[k] = copy[order[k]];
  };
  apply(d.id);
  apply(d.x);
  apply(d.y);
  apply(d.theta);
  apply(d.r);
  apply(d.flags);
  {
    std::vector<SolverBody> copy(d.solver.begin(), d.solver.begin() + n);
    for (std::size_t k = 0; k < n; ++k) d.solver[k] = copy[order[k]];
  }
  for (auto& L : d.loads) L.body = new_of_old[L.body];
  std::sort(d.loads.begin(), d.loads.end(),
            [](const ExternalLoad& a, const ExternalLoad& b) { return a.body < b.body; });
  for (auto& c : s.contacts) {
    c.i = new_of_old[c.i];
    if (c.j >= 0) {
      c.j = new_of_old[c.j];
      if (c.j < c.i) {
        // Same physical contact seen from the other side: n and t flip, so
        // P_n and P_t keep their values; the couple on i becomes the one on j.
        std::swap(c.i, c.j);
        c.shift = -c.shift;
        c.impulse[2] = -c.impulse[2];
        c.anchor ^= 1;
      }
    }
  }
  std::sort(s.contacts.begin(), s.contacts.end(), key_less);
}

}  // namespace

double detection_margin(const WorldState& s) {
  const Disks& d = s.disks;
  if (d.size() == 0) return 0.0;
  const auto [rmin_it, rmax_it] = std::minmax_element(d.r.begin(), d.r.end());
  // At least twice the creation gap of the largest pair, so bonds can form.
  return std::max(s.step.verlet_margin * 2.0 * *rmin_it,
                  2.0 * s.kinetics.delta_c * 2.0 * *rmax_it);
}

void sort_disks_into_cell_order(WorldState& s) {
  const Grid g = build_grid(s, detection_margin(s));
  const std::size_t n = s.disks.size();
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int32_t a, std::int32_t b) { return g.cell[a] < g.cell[b]; });
  permute_disks(s, order);
}

void rebuild_contacts(WorldState& s) {
  if (s.counters.rebuilds >= s.counters.next_reorder) {
    sort_disks_into_cell_order(s);
    s.counters.next_reorder = s.counters.rebuilds + kRebuildsBetweenReorders;
  }
  const double margin = detection_margin(s);
  const Grid g = build_grid(s, margin);
  const Disks& d = s.disks;
  const std::int32_t n = static_cast<std::int32_t>(d.size());

  // Candidate pairs as bare keys (12 bytes each): the contacts themselves
  // (64 bytes) are built once, in the merge, into a list sized exactly.
  struct Key {
    std::int32_t i, j, shift;
  };
  auto key_lt = [](const Key& a, const Key& b) {
    if (a.i != b.i) return a.i < b.i;
    if (a.j != b.j) return a.j < b.j;
    return a.shift < b.shift;
  };
  std::vector<Key> fresh;
  fresh.reserve(s.contacts.size() + d.size() / 4 + 16);
  std::vector<Key> mine;
  int cxs[3];
  for (std::int32_t i = 0; i < n; ++i) {
    mine.clear();
    const double xi = d.x[i], yi = d.y[i], ri = d.r[i];
    if (s.bottom.present && (yi - ri) - s.bottom.y < margin) mine.push_back(Key{i, kBottomWall, 0});
    if (s.top.present && s.top.y - (yi + ri) < margin) mine.push_back(Key{i, kTopWall, 0});
    const int cell = g.cell[i];
    const int cx = cell % g.nx, cy = cell / g.nx;
    int ncx = 0;
    for (int ox = -1; ox <= 1; ++ox) {
      int x = cx + ox;
      if (g.periodic) {
        x = (x % g.nx + g.nx) % g.nx;
      } else if (x < 0 || x >= g.nx) {
        continue;
      }
      bool seen = false;
      for (int q = 0; q < ncx; ++q) seen |= (cxs[q] == x);
      if (!seen) cxs[ncx++] = x;
    }
    for (int oy = -1; oy <= 1; ++oy) {
      const int y = cy + oy;
      if (y < 0 || y >= g.ny) continue;
      for (int q = 0; q < ncx; ++q) {
        const int c = y * g.nx + cxs[q];
        for (std::int32_t it = g.start[c]; it < g.start[c + 1]; ++it) {
          const std::int32_t j = g.items[it];
          if (j <= i) continue;
          double dx = d.x[j] - xi;
          std::int32_t shift = 0;
          if (s.periodic) {
            // Checked before rounding: lround of a huge or NaN ratio is undefined (UBSan, fuzzing).
            const double images = dx / s.width;
            if (!(std::abs(images) <= 32767.0))
              throw SimulationError(
                  "a contact's periodic image beyond 32767 widths (the disks have left the sample: speeds "
                  "or loads far beyond the case's scale)");
            shift = static_cast<std::int32_t>(-std::lround(images));
            dx += shift * s.width;
          }
          const double dy = d.y[j] - yi;
          const double reach = ri + d.r[j] + margin;
          if (dx * dx + dy * dy < reach * reach) mine.push_back(Key{i, j, shift});
        }
      }
    }
    std::sort(mine.begin(), mine.end(), key_lt);
    fresh.insert(fresh.end(), mine.begin(), mine.end());
  }

  // Merge: fresh pairs take the state of the old contact with the same key;
  // old bonded contacts that fell out of range stay. Counted first, so that
  // the new list is allocated once, to size.
  const auto& old = s.contacts;
  auto cmp = [](const Key& a, const Contact& b) {  // -1: a < b, 0: same key, 1: a > b
    if (a.i != b.i) return a.i < b.i ? -1 : 1;
    if (a.j != b.j) return a.j < b.j ? -1 : 1;
    if (a.shift != b.shift) return a.shift < b.shift ? -1 : 1;
    return 0;
  };
  auto merge = [&](auto&& emit_fresh, auto&& emit_old) {
    std::size_t a = 0, b = 0;
    while (a < fresh.size() || b < old.size()) {
      const int c = a == fresh.size() ? 1 : b == old.size() ? -1 : cmp(fresh[a], old[b]);
      if (c < 0) {
        emit_fresh(fresh[a++]);
      } else if (c > 0) {
        if (old[b].bonded) emit_old(old[b]);
        ++b;
      } else {
        emit_old(old[b]);
        ++a;
        ++b;
      }
    }
  };
  std::size_t count = 0;
  merge([&](const Key&) { ++count; }, [&](const Contact&) { ++count; });
  std::vector<Contact> merged;
  merged.reserve(count);
  merge(
      [&](const Key& k) {
        Contact c;
        c.i = k.i;
        c.j = k.j;
        c.shift = static_cast<std::int16_t>(k.shift);
        merged.push_back(c);
      },
      [&](const Contact& c) { merged.push_back(c); });
  fresh = std::vector<Key>();
  s.contacts.swap(merged);
  s.counters.drift = 0.0;
  ++s.counters.rebuilds;
}

Overlap largest_overlap(const WorldState& s) {
  WorldState copy;  // detection on a scratch copy: contacts only, no bonds
  copy.periodic = s.periodic;
  copy.width = s.width;
  copy.step = s.step;
  copy.bond = s.bond;
  copy.solver = s.solver;
  copy.kinetics = s.kinetics;
  copy.disks = s.disks;
  copy.counters.next_reorder = 1;  // never renumber here: report case-file ids
  copy.counters.rebuilds = 0;
  rebuild_contacts(copy);
  Overlap worst;
  for (const Contact& c : copy.contacts) {
    if (c.j < 0) continue;
    const PairGeometry pg = pair_geometry(copy, c);
    if (-pg.gap > worst.overlap) {
      worst.overlap = -pg.gap;
      worst.i = copy.disks.id[c.i];
      worst.j = copy.disks.id[c.j];
      if (worst.i > worst.j) std::swap(worst.i, worst.j);
    }
  }
  return worst;
}

}  // namespace cemcd::detail
