#include "nlgs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "contact_law.hpp"
#include "geometry.hpp"

namespace cemcd::detail {
namespace {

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
__attribute__((noinline)) Solution solve_rest(const Constraint& c, const Contact& t, const SolveLaws& L,
                                              const SolverBody& A, const SolverBody& B, double pn_trial) {
  const Derived d = derive(t, c, L);
  const double* P = t.impulse;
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
__attribute__((always_inline)) inline Solution local_solve(const Constraint& c, const Contact& t, const Derived& d, const SolveLaws& L,
                            const SolverBody& A, const SolverBody& B) {
  const double* P = t.impulse;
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
  return solve_rest(c, t, L, A, B, p0);
}

__attribute__((always_inline)) inline void apply(const Constraint& c, double dn, double dt, double dr, SolverBody& A, SolverBody& B) {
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

SolveLaws solve_laws(const WorldState& s) {
  SolveLaws L;
  L.mu_s[0] = s.unbonded_law.mu_s;
  L.mu_s[1] = s.bonded_law.mu_s;
  L.mu_r[0] = s.unbonded_law.mu_r;
  L.mu_r[1] = s.bonded_law.mu_r;
  L.h = s.bonded_law.h;
  L.sigma_a = s.bonded_law.sigma_a;
  L.dt = s.solver.dt;
  // Plastic rupture: no tangential or rolling creep is steered back (the
  // creep fields then hold the bond zone's shift, bonds.cpp).
  L.beta = s.kinetics.rupture == BondRupture::Plastic ? 0.0 : s.solver.creep_correction;
  return L;
}

void prepare(WorldState& s, std::vector<Constraint>& out) {
  const Disks& d = s.disks;
  const double dt = s.solver.dt;
  const std::size_t nc = s.contacts.size();
  // Scratch sized to the contacts, exactly: the contact list only changes
  // at a rebuild, which releases the scratch first (step()); reallocated
  // here too when it is too small or much too large.
  if (out.capacity() < nc || out.capacity() > nc + nc / 8 + 64) {
    std::vector<Constraint> fresh;
    fresh.reserve(nc);
    out.swap(fresh);
  }
  out.resize(nc);
  for (std::size_t idx = 0; idx < nc; ++idx) {
    Contact& ct = s.contacts[idx];
    Constraint& c = out[idx];
    const std::int32_t a = solver_index(d, ct.i);
    const std::int32_t b = ct.j < 0 ? wall_solver_index(d, ct.j) : solver_index(d, ct.j);
    const SolverBody& A = d.solver[a];
    const SolverBody& B = d.solver[b];
    if (a == b ||  // both parts of one rigid body (disks attached to a wall)
        A.imx + A.imy + A.iI + B.imx + B.imy + B.iI == 0.0) {  // nothing can move
      c = Constraint{};
      ct.impulse[0] = ct.impulse[1] = ct.impulse[2] = 0.0;  // contacts outside the solve carry none
      continue;
    }
    const PairGeometry g = pair_geometry(s, ct);
    const ContactLaw& law = ct.bonded ? s.bonded_law : s.unbonded_law;
    c.a = a;
    c.b = b;
    c.nx = g.nx;
    c.ny = g.ny;
    c.l = g.l;
    const double mur = law.mu_r * g.l;
    // Unbonded: predicted gap (apart at the end of the step => no force).
    // Bonded: the cement holds its gap, slip and rotation: the creep of the
    // previous steps (NLGS round-off) is steered back within one step.
    if (ct.bonded) {
      // Overlaps are always removed in full; the creep by the fraction beta.
      const double beta = s.solver.creep_correction;
      c.bias = (beta * (g.gap - ct.gap0) + (1.0 - beta) * std::min(g.gap, 0.0)) / dt;
    } else {
      c.bias = g.gap / dt;
    }
    invert_block(delassus(A, B, c.nx, c.ny, A.r, B.r), mur > 0.0, c.k);
    if (!(mur > 0.0)) ct.impulse[2] = 0.0;
  }
}

void warm_start(const WorldState& s, const std::vector<Constraint>& cs, std::vector<SolverBody>& bodies) {
  for_each_in_order(cs.size(), [&](std::size_t idx) __attribute__((always_inline)) {
    const Constraint& c = cs[idx];
    if (c.a < 0) return;
    const double* p = s.contacts[idx].impulse;
    apply(c, p[0], p[1], p[2], bodies[c.a], bodies[c.b]);
  });
}

void scale_impulses(WorldState& s, double fraction) {
  for (Contact& ct : s.contacts)
    for (double& p : ct.impulse) p *= fraction;
}

void warm_start_parts(const WorldState& s, const std::vector<Constraint>& cs, const Parts& parts,
                      std::vector<SolverBody>& bodies, bool parallel) {
  for_each_part(parts, parallel, [&](int, std::size_t b, std::size_t e) {
    for_each_in_order(e - b, [&](std::size_t k) __attribute__((always_inline)) {
      const std::size_t idx = b + k;
      if (!parts.inside[idx]) return;
      const Constraint& c = cs[idx];
      const double* p = s.contacts[idx].impulse;
      apply(c, p[0], p[1], p[2], bodies[c.a], bodies[c.b]);
    });
  });
  for (const std::uint32_t idx : parts.separator) {
    const Constraint& c = cs[idx];
    const double* p = s.contacts[idx].impulse;
    apply(c, p[0], p[1], p[2], bodies[c.a], bodies[c.b]);
  }
}

namespace {

// One contact's update: exact local solve, (over-relaxed) impulse change
// applied to both bodies, accumulated impulse updated in place.
template <bool kRelaxed>
__attribute__((always_inline)) inline void update(const Constraint& c, Contact& t, SolverBody* body, const SolveLaws& L, double relax) {
  SolverBody& A = body[c.a];
  SolverBody& B = body[c.b];
  const Derived d = derive(t, c, L);
  double* P = t.impulse;
  const Solution sol = local_solve(c, t, d, L, A, B);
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

// The same code compiled twice: for the baseline x86-64 instruction set and,
// where the CPU has it, with the AVX2 encodings (three-operand instructions:
// fewer register copies). No FMA: every operation and its rounding is the
// same, so both give the same bits.
template <bool kRelaxed, bool kMasked = false>
void sweep_baseline(Contact* ct, const Constraint* cc, SolverBody* body, std::size_t nc, const SolveLaws& L,
                    double relax, const std::uint8_t* inside = nullptr) {
  sweep_streams<kRelaxed, kMasked>(ct, cc, body, nc, L, relax, inside);
}
#if defined(__x86_64__) && defined(__GNUC__)
#define CEMCD_SWEEP_AVX2 1
template <bool kRelaxed, bool kMasked = false>
__attribute__((target("avx2"))) void sweep_avx2(Contact* ct, const Constraint* cc, SolverBody* body,
                                                std::size_t nc, const SolveLaws& L, double relax,
                                                const std::uint8_t* inside = nullptr) {
  sweep_streams<kRelaxed, kMasked>(ct, cc, body, nc, L, relax, inside);
}
bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

}  // namespace

void sweep(std::vector<Contact>& contacts, const std::vector<Constraint>& cs, std::vector<SolverBody>& bodies,
           const SolveLaws& L, double relax) {
  Contact* ct = contacts.data();
  const Constraint* cc = cs.data();
  SolverBody* body = bodies.data();
  const std::size_t nc = cs.size();
#if defined(CEMCD_SWEEP_AVX2)
  if (cpu_has_avx2()) {
    if (relax != 1.0) {
      sweep_avx2<true>(ct, cc, body, nc, L, relax);
    } else {
      sweep_avx2<false>(ct, cc, body, nc, L, relax);
    }
    return;
  }
#endif
  if (relax != 1.0) {
    sweep_baseline<true>(ct, cc, body, nc, L, relax);
  } else {
    sweep_baseline<false>(ct, cc, body, nc, L, relax);
  }
}

void sweep_baseline_isa(std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                        std::vector<SolverBody>& bodies, const SolveLaws& L, double relax) {
  if (relax != 1.0) {
    sweep_baseline<true>(contacts.data(), cs.data(), bodies.data(), cs.size(), L, relax);
  } else {
    sweep_baseline<false>(contacts.data(), cs.data(), bodies.data(), cs.size(), L, relax);
  }
}

bool sweep_uses_avx2() {
#if defined(CEMCD_SWEEP_AVX2)
  return cpu_has_avx2();
#else
  return false;
#endif
}

namespace {

template <bool kRelaxed>
void sweep_parts_t(Contact* ct, const Constraint* cc, SolverBody* body, const SolveLaws& L, const Parts& parts,
                   double relax, bool parallel) {
  const std::uint8_t* inside = parts.inside.data();
  // The parts' inside contacts touch disjoint bodies (parts.hpp): side by side.
  for_each_part(parts, parallel, [&](int, std::size_t b, std::size_t e) {
#if defined(CEMCD_SWEEP_AVX2)
    if (cpu_has_avx2()) {
      sweep_avx2<kRelaxed, true>(ct + b, cc + b, body, e - b, L, relax, inside + b);
      return;
    }
#endif
    sweep_baseline<kRelaxed, true>(ct + b, cc + b, body, e - b, L, relax, inside + b);
  });
  // Then the contacts between parts, one after the other.
  for (const std::uint32_t idx : parts.separator) update<kRelaxed>(cc[idx], ct[idx], body, L, relax);
}

}  // namespace

void sweep_parts(std::vector<Contact>& contacts, const std::vector<Constraint>& cs, std::vector<SolverBody>& bodies,
                 const SolveLaws& L, const Parts& parts, double relax, bool parallel) {
  if (relax != 1.0) {
    sweep_parts_t<true>(contacts.data(), cs.data(), bodies.data(), L, parts, relax, parallel);
  } else {
    sweep_parts_t<false>(contacts.data(), cs.data(), bodies.data(), L, parts, relax, parallel);
  }
}

namespace {

// The sums of the convergence check over some contacts, added in visiting order.
struct CheckSums {
  double sum_dp2 = 0.0, max_dp2 = 0.0, sum_p = 0.0;
  std::size_t n_loaded = 0;
  int open = 0, stick = 0, slide = 0, roll = 0;
};

__attribute__((always_inline)) inline void check_one(const Constraint& c, const Contact& t,
                                                     const std::vector<SolverBody>& bodies, const SolveLaws& L,
                                                     CheckSums& r) {
  const double* P = t.impulse;
  const SolverBody& A = bodies[c.a];
  const SolverBody& B = bodies[c.b];
  const Solution sol = local_solve(c, t, derive(t, c, L), L, A, B);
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

Residual finish_check(const CheckSums& a) {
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

CheckSums check_range_baseline(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                               const std::vector<SolverBody>& bodies, const SolveLaws& L,
                               const std::uint8_t* inside, std::size_t b, std::size_t e) {
  return check_range_body(contacts, cs, bodies, L, inside, b, e);
}
#if defined(CEMCD_SWEEP_AVX2)
__attribute__((target("avx2"))) CheckSums check_range_avx2(const std::vector<Contact>& contacts,
                                                           const std::vector<Constraint>& cs,
                                                           const std::vector<SolverBody>& bodies, const SolveLaws& L,
                                                           const std::uint8_t* inside, std::size_t b, std::size_t e) {
  return check_range_body(contacts, cs, bodies, L, inside, b, e);
}
#endif

Residual check_baseline(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                        const std::vector<SolverBody>& bodies, const SolveLaws& L) {
  return check_body(contacts, cs, bodies, L);
}
#if defined(CEMCD_SWEEP_AVX2)
__attribute__((target("avx2"))) Residual check_avx2(const std::vector<Contact>& contacts,
                                                    const std::vector<Constraint>& cs,
                                                    const std::vector<SolverBody>& bodies, const SolveLaws& L) {
  return check_body(contacts, cs, bodies, L);
}
#endif

}  // namespace

// As the sweep: the AVX2-encoded copy where the CPU has it (same bits).
Residual check(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
               const std::vector<SolverBody>& bodies, const SolveLaws& L) {
#if defined(CEMCD_SWEEP_AVX2)
  if (cpu_has_avx2()) return check_avx2(contacts, cs, bodies, L);
#endif
  return check_baseline(contacts, cs, bodies, L);
}

Residual check_parts(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                     const std::vector<SolverBody>& bodies, const SolveLaws& L, const Parts& parts, bool parallel) {
  std::vector<CheckSums> part(static_cast<std::size_t>(parts.n) + 1);
  const std::uint8_t* inside = parts.inside.data();
  for_each_part(parts, parallel, [&](int g, std::size_t b, std::size_t e) {
#if defined(CEMCD_SWEEP_AVX2)
    if (cpu_has_avx2()) {
      part[g] = check_range_avx2(contacts, cs, bodies, L, inside, b, e);
      return;
    }
#endif
    part[g] = check_range_baseline(contacts, cs, bodies, L, inside, b, e);
  });
  for (const std::uint32_t idx : parts.separator) check_one(cs[idx], contacts[idx], bodies, L, part.back());
  // Added in part order, the separator last: the same bits on any number of threads.
  CheckSums all = part[0];
  for (std::size_t g = 1; g < part.size(); ++g) {
    all.sum_dp2 += part[g].sum_dp2;
    all.max_dp2 = std::max(all.max_dp2, part[g].max_dp2);
    all.sum_p += part[g].sum_p;
    all.n_loaded += part[g].n_loaded;
    all.open += part[g].open;
    all.stick += part[g].stick;
    all.slide += part[g].slide;
    all.roll += part[g].roll;
  }
  return finish_check(all);
}

namespace {
// Which thresholds a bonded contact's step impulses sit at (within a relative
// 1e-9): the tension f_a, the sliding and the rolling bound (a bond without
// rolling resistance is always at the rolling one).
struct AtThreshold {
  bool open, slide, roll;
};
AtThreshold at_threshold(const Contact& ct, const Derived& d) {
  const double* P = ct.impulse;
  const double S = P[0] + d.fa;
  const double eps = 1e-9;
  return {S <= eps * (d.fa + std::abs(P[0])), std::abs(P[1]) >= (1.0 - eps) * d.mu * S,
          d.mur <= 0.0 || std::abs(P[2]) >= (1.0 - eps) * d.mur * S};
}
}  // namespace

bool opened_at_full_tension(const Contact& ct, const Constraint& c, const SolveLaws& L) {
  if (c.a < 0 || !ct.bonded) return false;
  return at_threshold(ct, derive(ct, c, L)).open;
}

bool bond_sticks(const Contact& ct, const Constraint& c, const SolveLaws& L) {
  if (!ct.bonded) return false;
  if (c.a < 0) return true;  // outside the solve: nothing moves the two sides apart
  const AtThreshold at = at_threshold(ct, derive(ct, c, L));
  return !at.open && !at.slide && !at.roll;
}

void store(const std::vector<Constraint>& cs, WorldState& s) {
  // Plastic rupture keeps the bond zone's shift in the creep fields (bonds.cpp).
  if (s.kinetics.rupture == BondRupture::Plastic) return;
  const SolveLaws L = solve_laws(s);
  const double dt = s.solver.dt;
  const std::vector<SolverBody>& bodies = s.disks.solver;
  const std::size_t nc = cs.size();
  for (std::size_t idx = 0; idx < nc; ++idx) {
    const Constraint& c = cs[idx];
    Contact& ct = s.contacts[idx];
    if (c.a < 0 || !ct.bonded) continue;
    // Creep of the step: the end-of-step local velocities with the biases
    // (what the bond actually did relative to where it should be), unless
    // the component sat at its threshold (plastic motion: the bond keeps it).
    const Derived d = derive(ct, c, L);
    const LocalVelocity u = local_velocity(c, d, bodies[c.a], bodies[c.b]);
    const AtThreshold at = at_threshold(ct, d);
    const bool slide = at.open || at.slide;
    const bool roll = at.open || at.roll;
    ct.creep_t = slide ? 0.0f : static_cast<float>(dt * u.ut);
    ct.creep_r = roll ? 0.0f : static_cast<float>(dt * u.wr);
    // gap0: re-read after the positions move (bonds stage) when open: see
    // opened_at_full_tension().
  }
}

void apply_impulse_change(const Constraint& c, double dn, double dt, double dr, SolverBody& A, SolverBody& B) {
  apply(c, dn, dt, dr, A, B);
}

ContactBounds contact_bounds(const Contact& ct, const Constraint& c, const SolveLaws& L) {
  const Derived d = derive(ct, c, L);
  return {d.fa, d.mu, d.mur};
}

void local_velocity_of(const Contact& ct, const Constraint& c, const std::vector<SolverBody>& bodies,
                       const SolveLaws& L, double u[3]) {
  const LocalVelocity v = local_velocity(c, derive(ct, c, L), bodies[c.a], bodies[c.b]);
  u[0] = v.un;
  u[1] = v.ut;
  u[2] = v.wr;
}

LocalSolution local_solution_of(const Contact& ct, const Constraint& c, const std::vector<SolverBody>& bodies,
                                const SolveLaws& L) {
  const Solution sol = local_solve(c, ct, derive(ct, c, L), L, bodies[c.a], bodies[c.b]);
  return {{sol.p[0], sol.p[1], sol.p[2]}, sol.status};
}

std::size_t count_active(const std::vector<Constraint>& cs) {
  std::size_t n = 0;
  for (const Constraint& c : cs) n += c.a >= 0;
  return n;
}

double force_y_on(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs, std::int32_t body,
                  double dt) {
  double fy = 0.0;
  for_each_in_order(cs.size(), [&](std::size_t idx) __attribute__((always_inline)) {
    const Constraint& c = cs[idx];
    if (c.a < 0) return;
    const double* p = contacts[idx].impulse;
    const double iy = p[0] * c.ny + p[1] * c.nx;  // y-impulse on b
    if (c.b == body) fy += iy;
    if (c.a == body) fy -= iy;
  });
  return fy / dt;
}

}  // namespace cemcd::detail
