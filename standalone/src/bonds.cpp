#include "bonds.hpp"

#include <cmath>

#include "geometry.hpp"
#include "nlgs.hpp"

namespace cemcd::detail {
namespace {

struct Frame {
  double ox = 0.0, oy = 0.0;  // origin, m (unwrapped x)
  double c = 1.0, s = 0.0;    // cos, sin of the body's angle
  Vec2 to_world(const float p[2]) const { return {ox + c * p[0] - s * p[1], oy + s * p[0] + c * p[1]}; }
  Vec2 to_body(Vec2 w) const {
    const double dx = w.x - ox, dy = w.y - oy;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
};

// Frames of the two sides: i's, and j's (its periodic image, or the wall's),
// `back` seconds before now: the positions less `back` times the velocity
// each body moved with in update_positions() (back = dt: the frames at the
// start of the step; 0: the present ones, velocities not read).
void frames(const WorldState& s, const Contact& ct, Frame& fi, Frame& fj, double back = 0.0) {
  const Disks& d = s.disks;
  const std::size_t n = d.size();
  auto disk_frame = [&](std::int32_t k, double x_shift) {
    double x = d.x[k], y = d.y[k], th = d.theta[k];
    const std::uint8_t f = d.flags[k];
    if (back != 0.0 && !(f & kFixed)) {
      const SolverBody& b = (f & kOnBottomWall) ? d.solver[n] : (f & kOnTopWall) ? d.solver[n + 1] : d.solver[k];
      x -= back * b.vx;
      y -= back * b.vy;
      th -= back * b.w;
    }
    return Frame{x + x_shift, y, std::cos(th), std::sin(th)};
  };
  fi = disk_frame(ct.i, 0.0);
  if (ct.j == kBottomWall) {
    fj = Frame{s.bottom.x_shift, s.bottom.y, 1.0, 0.0};  // the bottom wall never moves
  } else if (ct.j == kTopWall) {
    fj = Frame{s.top.x_shift, s.top.y, 1.0, 0.0};
    if (back != 0.0) {
      fj.ox -= back * d.solver[n + 1].vx;
      fj.oy -= back * d.solver[n + 1].vy;
    }
  } else {
    fj = disk_frame(ct.j, ct.shift * s.width);
  }
}

// Where B's bonded material point is in A's frame, given the two frames.
Vec2 point_in_anchor(const Contact& c, const Frame& fi, const Frame& fj) {
  const Frame& fa = c.anchor ? fj : fi;
  const Frame& fb = c.anchor ? fi : fj;
  return fa.to_body(fb.to_world(c.point_b));
}

}  // namespace

void anchor_bond(const WorldState& s, Contact& c) {
  Frame fi, fj;
  frames(s, c, fi, fj);
  const PairGeometry g = pair_geometry(s, c);
  c.gap0 = static_cast<float>(std::max(g.gap, 0.0));
  c.creep_t = 0.0f;
  c.creep_r = 0.0f;
  const Frame& fa = c.anchor ? fj : fi;
  const Frame& fb = c.anchor ? fi : fj;
  // B's material point at the contact: on B's surface, facing A.
  Vec2 pb;
  if (c.anchor == 0) {
    // B = j: j's surface point towards i (a wall: the foot of i on it).
    if (c.j < 0) {
      pb = {fi.ox, fj.oy};
    } else {
      pb = {fj.ox - g.rj * g.nx, fj.oy - g.rj * g.ny};
    }
  } else {
    pb = {fi.ox + g.ri * g.nx, fi.oy + g.ri * g.ny};  // B = i
  }
  const Vec2 in_b = fb.to_body(pb);
  const Vec2 in_a = fa.to_body(pb);
  c.point_b[0] = static_cast<float>(in_b.x);
  c.point_b[1] = static_cast<float>(in_b.y);
  c.ref_a[0] = static_cast<float>(in_a.x);
  c.ref_a[1] = static_cast<float>(in_a.y);
}

double bond_displacement(const WorldState& s, const Contact& c) {
  Frame fi, fj;
  frames(s, c, fi, fj);
  const Vec2 now = point_in_anchor(c, fi, fj);
  // Plastic rupture: the zone has moved with the point while the bond stuck
  // (by creep_t, creep_r: x, y in A's frame, m; see shift_zone_if_stuck).
  const bool plastic = s.kinetics.rupture == BondRupture::Plastic;
  const double zx = c.ref_a[0] + (plastic ? c.creep_t : 0.0f);
  const double zy = c.ref_a[1] + (plastic ? c.creep_r : 0.0f);
  return std::hypot(now.x - zx, now.y - zy);
}

void shift_zone_if_stuck(const WorldState& s, Contact& c, const Constraint& con, const SolveLaws& laws) {
  if (!bond_sticks(c, con, laws)) return;
  Frame fi, fj, fi0, fj0;
  frames(s, c, fi, fj);
  frames(s, c, fi0, fj0, s.step.dt);
  const Vec2 now = point_in_anchor(c, fi, fj), before = point_in_anchor(c, fi0, fj0);
  // The shift is small (creep, ~1e-10 m a step): kept apart from ref_a (~r),
  // where single precision could not hold it.
  c.creep_t = static_cast<float>(c.creep_t + (now.x - before.x));
  c.creep_r = static_cast<float>(c.creep_r + (now.y - before.y));
}

BreakCause rupture_cause(const Contact& c, const Constraint* con, const SolveLaws& laws) {
  if (con == nullptr || con->a < 0) return BreakCause::Stuck;
  const ContactBounds b = contact_bounds(c, *con, laws);
  const double* P = c.impulse;
  const double S = P[0] + b.fa;
  const double eps = 1e-9;
  if (S <= eps * (b.fa + std::abs(P[0]))) return BreakCause::Tension;
  const bool slide = std::abs(P[1]) >= (1.0 - eps) * b.mu * S;
  const bool roll = b.mur > 0.0 ? std::abs(P[2]) >= (1.0 - eps) * b.mur * S : !slide;
  if (slide && roll) return BreakCause::Mixed;
  if (slide) return BreakCause::Sliding;
  return roll ? BreakCause::Rolling : BreakCause::Stuck;
}

namespace {

// Where and how a bond broke (its contact point: the middle of the gap).
BondBreak break_record(const WorldState& s, const Contact& c, BreakCause cause) {
  const PairGeometry g = pair_geometry(s, c);
  const double from_i = g.ri + 0.5 * g.gap;  // wall: the gap is the disk's surface to the wall
  BondBreak b;
  b.x = s.disks.x[c.i] + from_i * g.nx;
  b.y = s.disks.y[c.i] + from_i * g.ny;
  b.nx = static_cast<float>(g.nx);
  b.ny = static_cast<float>(g.ny);
  b.cause = cause;
  return b;
}

}  // namespace

int break_bonds(WorldState& s, const std::vector<Constraint>* cs) {
  int broken = 0;
  s.last_breaks.clear();
  const SolveLaws laws = solve_laws(s);
  const bool have_cs = cs && cs->size() == s.contacts.size();
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    Contact& c = s.contacts[k];
    if (!c.bonded) continue;
    if (have_cs && opened_at_full_tension(c, (*cs)[k], laws)) {
      // Opened at full tension this step: the bond now holds the new gap.
      c.gap0 = static_cast<float>(std::max(pair_geometry(s, c).gap, 0.0));
    }
    if (have_cs && s.kinetics.rupture == BondRupture::Plastic) shift_zone_if_stuck(s, c, (*cs)[k], laws);
    const double l = c.j < 0 ? 2.0 * s.disks.r[c.i] : s.disks.r[c.i] + s.disks.r[c.j];
    if (bond_displacement(s, c) > s.kinetics.omega * l) {
      // Classified on the step's impulses, before the contact takes the unbonded law.
      s.last_breaks.push_back(break_record(s, c, rupture_cause(c, have_cs ? &(*cs)[k] : nullptr, laws)));
      c.bonded = 0;  // for good: the contact takes the unbonded (residual) law
      ++broken;
    }
  }
  s.counters.bonds_broken += broken;
  return broken;
}

int form_bonds(WorldState& s, bool reanchor) {
  int formed = 0;
  for (Contact& c : s.contacts) {
    if (c.bonded) {
      if (reanchor) {
        c.anchor = 0;
        anchor_bond(s, c);
      }
      continue;
    }
    const PairGeometry g = pair_geometry(s, c);
    if (g.gap < s.kinetics.delta_c * g.l) {
      ++formed;
      c.bonded = 1;
      c.anchor = 0;
      anchor_bond(s, c);
    }
  }
  s.counters.bonds_formed += formed;
  return formed;
}

}  // namespace cemcd::detail
