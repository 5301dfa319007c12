#include "nlgs.hpp"

#include <algorithm>
#include <cmath>

#include "contact_law.hpp"
#include "geometry.hpp"

namespace cemcd::detail {
namespace {

// Contacts are sorted by their first disk, so neighbours in the list share a
// body. Visiting them in kStride interleaved runs keeps successive updates on
// different bodies (no store-to-load stall) while staying cache-friendly.
constexpr std::size_t kStride = 4;

struct LocalVelocity {
  double un, ut, wr;
};

inline LocalVelocity local_velocity(const Constraint& c, const SolverBody& A, const SolverBody& B) {
  const double dvx = B.vx - A.vx, dvy = B.vy - A.vy;
  return {dvx * c.nx + dvy * c.ny + c.bias, -dvx * c.ny + dvy * c.nx - B.w * B.r - A.w * A.r + c.bias_t,
          A.w - B.w + c.bias_r};
}

// The exact local solution for the current velocities, into p_new.
inline Status local_solve(const Constraint& c, const SolverBody& A, const SolverBody& B,
                          double p_new[3]) {
  const LocalVelocity u = local_velocity(c, A, B);
  // Sticking trial with the precomputed inverse: u' = 0.
  const float* k = c.k;
  p_new[0] = c.p[0] - (k[0] * u.un + k[1] * u.ut + k[2] * u.wr);
  p_new[1] = c.p[1] - (k[1] * u.un + k[3] * u.ut + k[4] * u.wr);
  p_new[2] = c.p[2] - (k[2] * u.un + k[4] * u.ut + k[5] * u.wr);
  const double S = p_new[0] + c.fa;
  if (S >= 0.0 && std::abs(p_new[1]) <= c.mu * S && std::abs(p_new[2]) <= c.mur * S) {
    return Status::Stick;
  }
  if (S < 0.0) {
    // Likely open (a gap that stays open, or a bond at full tension): with
    // P = (-f_a dt, 0, 0) the normal velocity at the end of the step is
    // u_n - W_nn (P_n + f_a dt) - W_nt P_t; open if it does not close.
    const double tx = -c.ny, ty = c.nx;
    const double mx = A.imx + B.imx, my = A.imy + B.imy;
    const double wnn = mx * c.nx * c.nx + my * c.ny * c.ny;
    const double wnt = mx * c.nx * tx + my * c.ny * ty;
    if (u.un - wnn * (c.p[0] + c.fa) - wnt * c.p[1] >= 0.0) {
      p_new[0] = -c.fa;
      p_new[1] = 0.0;
      p_new[2] = 0.0;
      return Status::Open;
    }
  }
  // Otherwise the exact case analysis on the exact block.
  const bool rolling = c.mur > 0.0;
  const LocalW W = delassus(A, B, c.nx, c.ny, A.r, B.r);
  const double q[3] = {u.un - (W.nn * c.p[0] + W.nt * c.p[1]),
                       u.ut - (W.nt * c.p[0] + W.tt * c.p[1] + W.tr * c.p[2]),
                       u.wr - (W.tr * c.p[1] + W.rr * c.p[2])};
  return solve_local_exact(W, q, c.fa, c.mu, c.mur, rolling, p_new);
}

inline void apply(const Constraint& c, double dn, double dt, double dr, SolverBody& A,
                  SolverBody& B) {
  const double ix = dn * c.nx - dt * c.ny;  // impulse on b: dn n + dt t
  const double iy = dn * c.ny + dt * c.nx;
  A.vx -= A.imx * ix;
  A.vy -= A.imy * iy;
  A.w += A.iI * (dr - A.r * dt);
  B.vx += B.imx * ix;
  B.vy += B.imy * iy;
  B.w -= B.iI * (dr + B.r * dt);
}

}  // namespace

void prepare(const WorldState& s, std::vector<Constraint>& out) {
  const Disks& d = s.disks;
  const double dt = s.solver.dt;
  const std::size_t nc = s.contacts.size();
  out.clear();
  out.reserve(nc);
  const std::size_t run = (nc + kStride - 1) / kStride;
  for (std::size_t k = 0; k < run; ++k) {
    for (std::size_t r = 0; r < kStride; ++r) {
      const std::size_t idx = r * run + k;
      if (idx >= nc) continue;
      const Contact& ct = s.contacts[idx];
      const std::int32_t a = solver_index(d, ct.i);
      const std::int32_t b = ct.j < 0 ? wall_solver_index(d, ct.j) : solver_index(d, ct.j);
      if (a == b) continue;  // both parts of one rigid body (disks attached to a wall)
      const SolverBody& A = d.solver[a];
      const SolverBody& B = d.solver[b];
      if (A.imx + A.imy + A.iI + B.imx + B.imy + B.iI == 0.0) continue;  // nothing can move
      const PairGeometry g = pair_geometry(s, ct);
      const ContactLaw& law = ct.bonded ? s.bonded_law : s.unbonded_law;
      Constraint c;
      c.a = a;
      c.b = b;
      c.contact = static_cast<std::int32_t>(idx);
      c.nx = g.nx;
      c.ny = g.ny;
      c.fa = ct.bonded ? law.tensile_threshold(g.l) * dt : 0.0;
      c.mu = law.mu_s;
      c.mur = law.mu_r * g.l;
      // Unbonded: predicted gap (apart at the end of the step => no force).
      // Bonded: the cement holds its gap, slip and rotation: the creep of the
      // previous steps (NLGS round-off) is steered back within one step.
      if (ct.bonded) {
        // Overlaps are always removed in full; the creep by the fraction beta.
        const double beta = s.solver.creep_correction;
        c.bias = (beta * (g.gap - ct.gap0) + (1.0 - beta) * std::min(g.gap, 0.0)) / dt;
        c.bias_t = beta * ct.creep_t / dt;
        c.bias_r = beta * ct.creep_r / dt;
      } else {
        c.bias = g.gap / dt;
      }
      invert_block(delassus(A, B, c.nx, c.ny, A.r, B.r), c.mur > 0.0, c.k);
      c.p[0] = ct.impulse[0];
      c.p[1] = ct.impulse[1];
      c.p[2] = c.mur > 0.0 ? ct.impulse[2] : 0.0;
      out.push_back(c);
    }
  }
}

void warm_start(const std::vector<Constraint>& cs, std::vector<SolverBody>& bodies) {
  for (const Constraint& c : cs) apply(c, c.p[0], c.p[1], c.p[2], bodies[c.a], bodies[c.b]);
}

void sweep(std::vector<Constraint>& cs, std::vector<SolverBody>& bodies, double relax) {
  for (Constraint& c : cs) {
    SolverBody& A = bodies[c.a];
    SolverBody& B = bodies[c.b];
    double p[3];
    const Status st = local_solve(c, A, B, p);
    if (relax != 1.0 && st == Status::Stick) {
      // Over-relaxation of sticking updates (SOR in the linear regime). A
      // relaxed impulse outside the shifted cone is not projected: the exact
      // update is kept, so the fixed point is the exact one (a clamped
      // overshoot would pin sticking contacts on the cone's surface).
      double r[3];
      for (int q = 0; q < 3; ++q) r[q] = c.p[q] + relax * (p[q] - c.p[q]);
      const double S = r[0] + c.fa;
      if (S >= 0.0 && std::abs(r[1]) <= c.mu * S && std::abs(r[2]) <= c.mur * S) {
        p[0] = r[0];
        p[1] = r[1];
        p[2] = r[2];
      }
    }
    apply(c, p[0] - c.p[0], p[1] - c.p[1], p[2] - c.p[2], A, B);
    c.p[0] = p[0];
    c.p[1] = p[1];
    c.p[2] = p[2];
  }
}

Residual check(const std::vector<Constraint>& cs, const std::vector<SolverBody>& bodies) {
  Residual r;
  double sum_dp2 = 0.0, max_dp2 = 0.0, sum_p = 0.0;
  std::size_t n_loaded = 0;
  for (const Constraint& c : cs) {
    double p[3];
    const SolverBody& A = bodies[c.a];
    const SolverBody& B = bodies[c.b];
    const Status st = local_solve(c, A, B, p);
    // P_r / l compares with P_n, P_t (l: mean diameter; a wall has r = 0).
    const double l = A.r > 0.0 && B.r > 0.0 ? A.r + B.r : 2.0 * std::max(A.r, B.r);
    const double inv_l = l > 0.0 ? 1.0 / l : 0.0;
    const double dn = p[0] - c.p[0], dt = p[1] - c.p[1], dr = (p[2] - c.p[2]) * inv_l;
    const double dp2 = dn * dn + dt * dt + dr * dr;
    const double pr = c.p[2] * inv_l;
    const double pn = std::sqrt(c.p[0] * c.p[0] + c.p[1] * c.p[1] + pr * pr);
    sum_dp2 += dp2;
    max_dp2 = std::max(max_dp2, dp2);
    if (pn > 0.0 || dp2 > 0.0) {
      sum_p += pn;
      ++n_loaded;
    }
    switch (st) {
      case Status::Open: ++r.open; break;
      case Status::Stick: ++r.stick; break;
      case Status::Slide: ++r.slide; break;
      case Status::Roll: ++r.roll; break;
    }
  }
  if (n_loaded == 0) return r;  // nothing loaded, nothing moving: converged
  const double mean_p = sum_p / static_cast<double>(n_loaded);
  if (!(mean_p > 0.0)) {
    r.qm = r.max = HUGE_VAL;
    return r;
  }
  r.qm = std::sqrt(sum_dp2 / static_cast<double>(n_loaded)) / mean_p;
  r.max = std::sqrt(max_dp2) / mean_p;
  return r;
}

void store(const std::vector<Constraint>& cs, WorldState& s) {
  const double dt = s.solver.dt;
  const std::vector<SolverBody>& bodies = s.disks.solver;
  for (const Constraint& c : cs) {
    Contact& ct = s.contacts[c.contact];
    ct.impulse[0] = c.p[0];
    ct.impulse[1] = c.p[1];
    ct.impulse[2] = c.p[2];
    if (!ct.bonded) continue;
    // Creep of the step: the end-of-step local velocities with the biases
    // (what the bond actually did relative to where it should be), unless
    // the component sat at its threshold (plastic motion: the bond keeps it).
    const LocalVelocity u = local_velocity(c, bodies[c.a], bodies[c.b]);
    const double S = c.p[0] + c.fa;
    const double eps = 1e-9;
    const bool open = S <= eps * (c.fa + std::abs(c.p[0]));
    const bool slide = open || std::abs(c.p[1]) >= (1.0 - eps) * c.mu * S;
    const bool roll = open || c.mur <= 0.0 || std::abs(c.p[2]) >= (1.0 - eps) * c.mur * S;
    ct.creep_t = slide ? 0.0f : static_cast<float>(dt * u.ut);
    ct.creep_r = roll ? 0.0f : static_cast<float>(dt * u.wr);
    // gap0: re-read after the positions move (bonds stage), when open.
    ct.opened = open ? 1 : 0;
  }
}

}  // namespace cemcd::detail
