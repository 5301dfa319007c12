// The proximal problem of a step (proximal.hpp).
#include "proximal.hpp"

#include <algorithm>
#include <cmath>

#include "../contact_law.hpp"

namespace cemcd::detail {

void proximal_center(ProximalProblem& p, const std::vector<Contact>& contacts, const std::vector<Constraint>& cs) {
  p.warm.assign(3 * cs.size(), 0.0);
  for (std::size_t k = 0; k < cs.size(); ++k)
    if (cs[k].a >= 0)
      for (int q = 0; q < 3; ++q) p.warm[3 * k + q] = contacts[k].impulse[q];
}

void proximal_begin(ProximalProblem& p, const std::vector<Constraint>& cs, const std::vector<SolverBody>& bodies,
                    double stiffness) {
  const std::size_t nc = cs.size();
  p.gamma.assign(3 * nc, 0.0);
  for (std::size_t k = 0; k < nc; ++k) {
    const Constraint& c = cs[k];
    if (c.a < 0) continue;
    const LocalW W = delassus(bodies[c.a], bodies[c.b], c.nx, c.ny, bodies[c.a].r, bodies[c.b].r);
    p.gamma[3 * k] = W.nn / stiffness;
    p.gamma[3 * k + 1] = W.tt / stiffness;
    p.gamma[3 * k + 2] = W.rr / stiffness;
  }
}

LocalSolution proximal_local_solution(const ProximalProblem& p, std::size_t k, const Contact& ct,
                                      const Constraint& c, const std::vector<SolverBody>& bodies,
                                      const SolveLaws& laws) {
  const SolverBody& A = bodies[c.a];
  const SolverBody& B = bodies[c.b];
  LocalW W = delassus(A, B, c.nx, c.ny, A.r, B.r);
  double u[3];
  local_velocity_of(ct, c, bodies, laws, u);
  const double* P = ct.impulse;
  const double* g = &p.gamma[3 * k];
  const double* w = &p.warm[3 * k];
  // q~: the free local velocity of the proximal law, u~ = (W + Gamma) P + q~.
  const double q[3] = {u[0] - (W.nn * P[0] + W.nt * P[1]) - g[0] * w[0],
                       u[1] - (W.nt * P[0] + W.tt * P[1] + W.tr * P[2]) - g[1] * w[1],
                       u[2] - (W.tr * P[1] + W.rr * P[2]) - g[2] * w[2]};
  W.nn += g[0];
  W.tt += g[1];
  W.rr += g[2];
  const ContactBounds b = contact_bounds(ct, c, laws);
  LocalSolution out{{P[0], P[1], P[2]}, Status::Stick};
  out.status = solve_local_exact(W, q, b.fa, b.mu, b.mur, b.mur > 0.0, out.p);
  return out;
}

void proximal_sweep(const ProximalProblem& p, std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                    std::vector<SolverBody>& bodies, const SolveLaws& laws) {
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Constraint& c = cs[k];
    if (c.a < 0) continue;
    const LocalSolution s = proximal_local_solution(p, k, contacts[k], c, bodies, laws);
    double* P = contacts[k].impulse;
    apply_impulse_change(c, s.p[0] - P[0], s.p[1] - P[1], s.p[2] - P[2], bodies[c.a], bodies[c.b]);
    P[0] = s.p[0];
    P[1] = s.p[1];
    P[2] = s.p[2];
  }
}

NaturalMapResidual natural_map(const ProximalProblem* p, const std::vector<Contact>& contacts,
                               const std::vector<Constraint>& cs, const std::vector<SolverBody>& bodies,
                               const SolveLaws& laws) {
  double sum_r2 = 0.0, max_r2 = 0.0, sum_p = 0.0;
  std::size_t n_loaded = 0;
  const bool prox = p != nullptr && p->gamma.size() == 3 * cs.size();
  for (std::size_t k = 0; k < cs.size() && k < contacts.size(); ++k) {
    const Constraint& c = cs[k];
    if (c.a < 0) continue;
    const Contact& ct = contacts[k];
    const SolverBody& A = bodies[c.a];
    const SolverBody& B = bodies[c.b];
    const LocalW W = delassus(A, B, c.nx, c.ny, A.r, B.r);
    const ContactBounds b = contact_bounds(ct, c, laws);
    double u[3];
    local_velocity_of(ct, c, bodies, laws, u);
    const double* P = ct.impulse;
    if (prox)
      for (int q = 0; q < 3; ++q) u[q] += p->gamma[3 * k + q] * (P[q] - p->warm[3 * k + q]);
    const double rn = W.nn > 0.0 ? 1.0 / W.nn : 0.0, rt = W.tt > 0.0 ? 1.0 / W.tt : 0.0;
    const double rr = W.rr > 0.0 ? 1.0 / W.rr : 0.0;
    const double S = P[0] + b.fa, Sp = std::max(S, 0.0);
    const double r_n = S - std::max(0.0, S - rn * u[0]);
    const double r_t = P[1] - std::clamp(P[1] - rt * u[1], -b.mu * Sp, b.mu * Sp);
    const double lim_r = b.mur * Sp;
    const double inv_l = c.l > 0.0 ? 1.0 / c.l : 0.0;
    const double r_r = (P[2] - std::clamp(P[2] - rr * u[2], -lim_r, lim_r)) * inv_l;
    const double r2 = r_n * r_n + r_t * r_t + r_r * r_r;
    const double pr = P[2] * inv_l;
    const double pm = std::sqrt(P[0] * P[0] + P[1] * P[1] + pr * pr);
    sum_r2 += r2;
    max_r2 = std::max(max_r2, r2);
    if (pm > 0.0 || r2 > 0.0) {
      sum_p += pm;
      ++n_loaded;
    }
  }
  NaturalMapResidual out;
  if (n_loaded == 0) return out;
  const double mean_p = sum_p / static_cast<double>(n_loaded);
  if (!(mean_p > 0.0)) {
    out.rms = out.max = HUGE_VAL;
    return out;
  }
  out.rms = std::sqrt(sum_r2 / static_cast<double>(n_loaded)) / mean_p;
  out.max = std::sqrt(max_r2) / mean_p;
  return out;
}

}  // namespace cemcd::detail
