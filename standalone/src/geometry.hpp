// Pair geometry of a contact from the state: normal, gap, mean diameter.
// Positions are kept unwrapped in x; a contact's periodic image is its shift.
#pragma once

#include <cmath>

#include "cemcd/state.hpp"

namespace cemcd::detail {

struct PairGeometry {
  double nx = 0.0, ny = 0.0;  // unit normal i -> j
  double gap = 0.0;           // m (negative: overlap)
  double l = 0.0;             // mean diameter (wall: the disk's diameter), m
  double ri = 0.0, rj = 0.0;  // radii (rj = 0 for a wall), m
  double dx = 0.0, dy = 0.0;  // centre i -> centre j (its image), m; wall: 0
};

inline PairGeometry pair_geometry(const WorldState& s, const Contact& c) {
  const Disks& d = s.disks;
  PairGeometry g;
  g.ri = d.r[c.i];
  if (c.j == kBottomWall) {
    g.nx = 0.0;
    g.ny = -1.0;
    g.gap = (d.y[c.i] - g.ri) - s.bottom.y;
    g.l = 2.0 * g.ri;
    return g;
  }
  if (c.j == kTopWall) {
    g.nx = 0.0;
    g.ny = 1.0;
    g.gap = s.top.y - (d.y[c.i] + g.ri);
    g.l = 2.0 * g.ri;
    return g;
  }
  g.rj = d.r[c.j];
  g.dx = d.x[c.j] + c.shift * s.width - d.x[c.i];
  g.dy = d.y[c.j] - d.y[c.i];
  const double dist = std::sqrt(g.dx * g.dx + g.dy * g.dy);
  if (dist > 0.0) {
    g.nx = g.dx / dist;
    g.ny = g.dy / dist;
  } else {
    g.nx = 1.0;  // coincident centres: any direction (the input check forbids this)
    g.ny = 0.0;
  }
  g.gap = dist - g.ri - g.rj;
  g.l = g.ri + g.rj;
  return g;
}

// Solver body of a disk: its own, or its wall's while it is attached.
inline std::int32_t solver_index(const Disks& d, std::int32_t k) {
  const std::int32_t n = static_cast<std::int32_t>(d.size());
  if (d.flags[k] & kOnBottomWall) return n;
  if (d.flags[k] & kOnTopWall) return n + 1;
  return k;
}
inline std::int32_t wall_solver_index(const Disks& d, std::int32_t wall) {
  const std::int32_t n = static_cast<std::int32_t>(d.size());
  return wall == kBottomWall ? n : n + 1;
}

inline double wrap_x(double x, double width) {
  if (width <= 0.0) return x;
  double w = std::fmod(x, width);
  if (w < 0.0) w += width;
  if (w >= width) w -= width;
  return w;
}

}  // namespace cemcd::detail
