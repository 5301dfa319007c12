// The NLGS's passes over the flat arrays, one free function each: the laws
// of the step (solve_laws), this step's constraint scratch (prepare), the
// warm start, the bonds' creep after the solve (store) and what other parts
// read of a contact (contact_bounds, local_velocity_of, local_solution_of).
// The sweep and the check are in nlgs_isa.cpp, the per-contact physics in
// nlgs_kernel.hpp.
#include "nlgs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "contact_law.hpp"
#include "geometry.hpp"
#include "nlgs_kernel.hpp"

namespace cemcd::detail {

using namespace kernel;

SolveLaws solve_laws(const WorldState& s) {
  SolveLaws L;
  L.mu_s[0] = s.unbonded_law.mu_s;
  L.mu_s[1] = s.bonded_law.mu_s;
  L.mu_r[0] = s.unbonded_law.mu_r;
  L.mu_r[1] = s.bonded_law.mu_r;
  L.h = s.bonded_law.h;
  L.sigma_a = s.bonded_law.sigma_a;
  L.dt = s.step.dt;
  // Plastic rupture: no tangential or rolling creep is steered back (the
  // creep fields then hold the bond zone's shift, bonds.cpp).
  L.beta = s.kinetics.rupture == BondRupture::Plastic ? 0.0 : s.bond.creep_correction;
  return L;
}

void prepare(WorldState& s, std::vector<Constraint>& out) {
  const Disks& d = s.disks;
  const double dt = s.step.dt;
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
      const double beta = s.bond.creep_correction;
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
  const double dt = s.step.dt;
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

void apply_impulse_change(const Constraint& c, double dpn, double dpt, double dpr, SolverBody& A, SolverBody& B) {
  apply(c, dpn, dpt, dpr, A, B);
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
