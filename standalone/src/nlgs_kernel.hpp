// The per-contact physics of the NLGS (Jean-Moreau contact dynamics), shared
// by its passes (nlgs.cpp) and by the instruction-set copies of the sweep and
// the check (nlgs_isa.cpp): per contact, the law's derived values (derive),
// the local velocity with its biases (local_velocity), the exact local
// solution (local_solve: a sticking trial with the stored inverse block,
// then the case analysis of contact_law.hpp out of line), the impulse change
// applied to both bodies (apply), one Gauss-Seidel update (update), a sweep
// in four interleaved streams (sweep_streams) and the convergence check's
// per-contact sums (check_one). Names: ct a contact (its persistent record),
// c its constraint (this step's scratch), P its accumulated impulses, dp* an
// impulse change; dt is only ever the time step.
#pragma once

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "contact_law.hpp"
#include "nlgs.hpp"

namespace cemcd::detail::kernel {

// Visit the contacts in the interleaved order (see nlgs.hpp); f(k).
template <class F>
__attribute__((always_inline)) inline void for_each_in_order(std::size_t nc, F&& f) {
  const std::size_t run = (nc + kStride - 1) / kStride;
  for (std::size_t k = 0; k < run; ++k) {
    for (std::size_t r = 0; r < kStride; ++r) {
      const std::size_t idx = r * run + k;
      if (idx < nc) f(idx);
    }
  }
}

// Per-contact values derived from the law (by the bonded flag), l and the
// creep fields: the same bits as when they were stored.
struct Derived {
  double mu, mur, fa, bias_t, bias_r;
};

__attribute__((always_inline)) inline Derived derive(const Contact& ct, const Constraint& c, const SolveLaws& L) {
  const int b = ct.bonded != 0;
  Derived d;
  d.mu = L.mu_s[b];
  d.mur = L.mu_r[b] * c.l;
  if (b) {
    d.fa = L.h * c.l * L.sigma_a * L.dt;
    // beta creep / dt for (t, r): one packed division (the same IEEE result per lane).
#if defined(__SSE2__)
    const __m128d creep = _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(&ct.creep_t))));
    const __m128d bias = _mm_div_pd(_mm_mul_pd(_mm_set1_pd(L.beta), creep), _mm_set1_pd(L.dt));
    d.bias_t = _mm_cvtsd_f64(bias);
    d.bias_r = _mm_cvtsd_f64(_mm_unpackhi_pd(bias, bias));
#else
    d.bias_t = L.beta * ct.creep_t / L.dt;
    d.bias_r = L.beta * ct.creep_r / L.dt;
#endif
  } else {
    d.fa = d.bias_t = d.bias_r = 0.0;
  }
  return d;
}

struct LocalVelocity {
  double un, ut, wr;
};

__attribute__((always_inline)) inline LocalVelocity local_velocity(const Constraint& c, const Derived& d, const SolverBody& A,
                                    const SolverBody& B) {
  const double dvx = B.vx - A.vx, dvy = B.vy - A.vy;
  return {dvx * c.nx + dvy * c.ny + c.bias, -dvx * c.ny + dvy * c.nx - B.w * B.r - A.w * A.r + d.bias_t,
          A.w - B.w + d.bias_r};
}

struct Solution {
  double p[3];
  Status status;
};

// Everything but a sticking contact: open, or the exact case analysis.
// Out of line, recomputing what it needs, so that the sticking path keeps
// everything in registers.
inline __attribute__((noinline)) Solution solve_rest(const Constraint& c, const Contact& ct, const SolveLaws& L,
                                              const SolverBody& A, const SolverBody& B, double pn_trial) {
  const Derived d = derive(ct, c, L);
  const double* P = ct.impulse;
  const LocalVelocity u = local_velocity(c, d, A, B);
  const double S = pn_trial + d.fa;
  Solution out;
  if (S < 0.0) {
    // Likely open (a gap that stays open, or a bond at full tension): with
    // P = (-f_a dt, 0, 0) the normal velocity at the end of the step is
    // u_n - W_nn (P_n + f_a dt) - W_nt P_t; open if it does not close.
    const double tx = -c.ny, ty = c.nx;
    const double mx = A.imx + B.imx, my = A.imy + B.imy;
    const double wnn = mx * c.nx * c.nx + my * c.ny * c.ny;
    const double wnt = mx * c.nx * tx + my * c.ny * ty;
    if (u.un - wnn * (P[0] + d.fa) - wnt * P[1] >= 0.0) {
      out.p[0] = -d.fa;
      out.p[1] = 0.0;
      out.p[2] = 0.0;
      out.status = Status::Open;
      return out;
    }
  }
  // Otherwise the exact case analysis on the exact block.
  const bool rolling = d.mur > 0.0;
  const LocalW W = delassus(A, B, c.nx, c.ny, A.r, B.r);
  const double q[3] = {u.un - (W.nn * P[0] + W.nt * P[1]),
                       u.ut - (W.nt * P[0] + W.tt * P[1] + W.tr * P[2]),
                       u.wr - (W.tr * P[1] + W.rr * P[2])};
  // The trial impulse is solve_local_exact's in/out argument (its value is not read).
  const float* k = c.k;
  out.p[0] = P[0] - (k[0] * u.un + k[1] * u.ut + k[2] * u.wr);
  out.p[1] = P[1] - (k[1] * u.un + k[3] * u.ut + k[4] * u.wr);
  out.p[2] = P[2] - (k[2] * u.un + k[4] * u.ut + k[5] * u.wr);
  out.status = solve_local_exact(W, q, d.fa, d.mu, d.mur, rolling, out.p);
  return out;
}

// The exact local solution for the current velocities.
__attribute__((always_inline)) inline Solution local_solve(const Constraint& c, const Contact& ct, const Derived& d, const SolveLaws& L,
                            const SolverBody& A, const SolverBody& B) {
  const double* P = ct.impulse;
  const LocalVelocity u = local_velocity(c, d, A, B);
  // Sticking trial with the precomputed inverse: u' = 0.
  const float* k = c.k;
  const double p0 = P[0] - (k[0] * u.un + k[1] * u.ut + k[2] * u.wr);
  const double p1 = P[1] - (k[1] * u.un + k[3] * u.ut + k[4] * u.wr);
  const double p2 = P[2] - (k[2] * u.un + k[4] * u.ut + k[5] * u.wr);
  const double S = p0 + d.fa;
  if (__builtin_expect(S >= 0.0 && std::abs(p1) <= d.mu * S && std::abs(p2) <= d.mur * S, 1)) {
    return Solution{{p0, p1, p2}, Status::Stick};
  }
  return solve_rest(c, ct, L, A, B, p0);
}

__attribute__((always_inline)) inline void apply(const Constraint& c, double dpn, double dpt, double dpr, SolverBody& A, SolverBody& B) {
  const double ix = dpn * c.nx - dpt * c.ny;  // impulse on b: dpn n + dpt t
  const double iy = dpn * c.ny + dpt * c.nx;
  A.vx -= A.imx * ix;
  A.vy -= A.imy * iy;
  A.w += A.iI * (dpr - A.r * dpt);
  B.vx += B.imx * ix;
  B.vy += B.imy * iy;
  B.w -= B.iI * (dpr + B.r * dpt);
}

// One contact's update: exact local solve, (over-relaxed) impulse change
// applied to both bodies, accumulated impulse updated in place.
template <bool kRelaxed>
__attribute__((always_inline)) inline void update(const Constraint& c, Contact& ct, SolverBody* body, const SolveLaws& L, double relax) {
  SolverBody& A = body[c.a];
  SolverBody& B = body[c.b];
  const Derived d = derive(ct, c, L);
  double* P = ct.impulse;
  const Solution sol = local_solve(c, ct, d, L, A, B);
  double p[3] = {sol.p[0], sol.p[1], sol.p[2]};
  if (kRelaxed && sol.status == Status::Stick) {
    // Over-relaxation of sticking updates (SOR in the linear regime). A
    // relaxed impulse outside the shifted cone is not projected: the exact
    // update is kept, so the fixed point is the exact one (a clamped
    // overshoot would pin sticking contacts on the cone's surface).
    double r[3];
    for (int q = 0; q < 3; ++q) r[q] = P[q] + relax * (p[q] - P[q]);
    const double S = r[0] + d.fa;
    if (S >= 0.0 && std::abs(r[1]) <= d.mu * S && std::abs(r[2]) <= d.mur * S) {
      p[0] = r[0];
      p[1] = r[1];
      p[2] = r[2];
    }
  }
  apply(c, p[0] - P[0], p[1] - P[1], p[2] - P[2], A, B);
  P[0] = p[0];
  P[1] = p[1];
  P[2] = p[2];
}

// The interleaved order of for_each_in_order, written out: kStride streams
// advanced together, so the hot loop has no index arithmetic beyond pointer
// increments, and the next records of each stream are prefetched.
// kMasked: only the contacts with inside[idx] set (one part of a split, see parts.hpp).
template <bool kRelaxed, bool kMasked = false>
__attribute__((always_inline)) inline void sweep_streams(Contact* ct, const Constraint* cc, SolverBody* body, std::size_t nc, const SolveLaws& L,
                   double relax, const std::uint8_t* inside = nullptr) {
  static_assert(kStride == 4, "the sweep is written for four streams");
  const std::size_t run = (nc + kStride - 1) / kStride;
  const std::size_t full = nc >= 3 * run ? nc - 3 * run : 0;  // positions where all four streams are in range
  const Constraint* c0 = cc;
  Contact* t0 = ct;
  // Prefetch, per stream: the records kAhead positions ahead, and the two
  // bodies of the constraint kAhead / 2 ahead (its record is in cache by then).
  constexpr std::size_t kAhead = 16;
  std::size_t k = 0;
  for (; k < full; ++k) {
    if (k + kAhead < run) {
      for (std::size_t r = 0; r < kStride; ++r) {
        __builtin_prefetch(c0 + r * run + k + kAhead);
        __builtin_prefetch(t0 + r * run + k + kAhead, 1);
        const Constraint& n = c0[r * run + k + kAhead / 2];
        if (n.a >= 0) {
          __builtin_prefetch(body + n.a, 1);
          __builtin_prefetch(body + n.b, 1);
        }
      }
    }
    for (std::size_t r = 0; r < kStride; ++r) {
      const Constraint& c = c0[r * run + k];
      if (kMasked ? inside[r * run + k] != 0 : c.a >= 0) update<kRelaxed>(c, t0[r * run + k], body, L, relax);
    }
  }
  for (; k < run; ++k) {
    for (std::size_t r = 0; r < kStride; ++r) {
      const std::size_t idx = r * run + k;
      if (idx < nc && (kMasked ? inside[idx] != 0 : cc[idx].a >= 0)) update<kRelaxed>(cc[idx], ct[idx], body, L, relax);
    }
  }
}

// The sums of the convergence check over some contacts, added in visiting order.
struct CheckSums {
  double sum_dp2 = 0.0, max_dp2 = 0.0, sum_p = 0.0;
  std::size_t n_loaded = 0;
  int open = 0, stick = 0, slide = 0, roll = 0;
};

__attribute__((always_inline)) inline void check_one(const Constraint& c, const Contact& ct,
                                                     const std::vector<SolverBody>& bodies, const SolveLaws& L,
                                                     CheckSums& r) {
  const double* P = ct.impulse;
  const SolverBody& A = bodies[c.a];
  const SolverBody& B = bodies[c.b];
  const Solution sol = local_solve(c, ct, derive(ct, c, L), L, A, B);
  const double* p = sol.p;
  const Status st = sol.status;
  // P_r / l compares with P_n, P_t (l: mean diameter; a wall has r = 0).
  const double l = A.r > 0.0 && B.r > 0.0 ? A.r + B.r : 2.0 * std::max(A.r, B.r);
  const double inv_l = l > 0.0 ? 1.0 / l : 0.0;
  const double dn = p[0] - P[0], dt = p[1] - P[1], dr = (p[2] - P[2]) * inv_l;
  const double dp2 = dn * dn + dt * dt + dr * dr;
  const double pr = P[2] * inv_l;
  const double pn = std::sqrt(P[0] * P[0] + P[1] * P[1] + pr * pr);
  r.sum_dp2 += dp2;
  r.max_dp2 = std::max(r.max_dp2, dp2);
  if (pn > 0.0 || dp2 > 0.0) {
    r.sum_p += pn;
    ++r.n_loaded;
  }
  switch (st) {
    case Status::Open: ++r.open; break;
    case Status::Stick: ++r.stick; break;
    case Status::Slide: ++r.slide; break;
    case Status::Roll: ++r.roll; break;
  }
}

inline Residual finish_check(const CheckSums& a) {
  Residual r;
  r.open = a.open;
  r.stick = a.stick;
  r.slide = a.slide;
  r.roll = a.roll;
  if (a.n_loaded == 0) return r;  // nothing loaded, nothing moving: converged
  const double mean_p = a.sum_p / static_cast<double>(a.n_loaded);
  if (!(mean_p > 0.0)) {
    r.qm = r.max = HUGE_VAL;
    return r;
  }
  r.qm = std::sqrt(a.sum_dp2 / static_cast<double>(a.n_loaded)) / mean_p;
  r.max = std::sqrt(a.max_dp2) / mean_p;
  return r;
}

__attribute__((always_inline)) inline Residual check_body(const std::vector<Contact>& contacts,
                                                          const std::vector<Constraint>& cs,
                                                          const std::vector<SolverBody>& bodies,
                                                          const SolveLaws& L) {
  CheckSums sums;
  for_each_in_order(cs.size(), [&](std::size_t idx) __attribute__((always_inline)) {
    const Constraint& c = cs[idx];
    if (c.a >= 0) check_one(c, contacts[idx], bodies, L, sums);
  });
  return finish_check(sums);
}

// One part's inside contacts [b, e), in the sweep's interleaved order.
__attribute__((always_inline)) inline CheckSums check_range_body(const std::vector<Contact>& contacts,
                                                                 const std::vector<Constraint>& cs,
                                                                 const std::vector<SolverBody>& bodies,
                                                                 const SolveLaws& L, const std::uint8_t* inside,
                                                                 std::size_t b, std::size_t e) {
  CheckSums sums;
  for_each_in_order(e - b, [&](std::size_t k) __attribute__((always_inline)) {
    const std::size_t idx = b + k;
    if (inside[idx]) check_one(cs[idx], contacts[idx], bodies, L, sums);
  });
  return sums;
}

}  // namespace cemcd::detail::kernel
