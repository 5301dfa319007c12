// solver.method = "anderson": Anderson acceleration (type II, depth
// anderson_depth) of the NLGS map G, one sweep: P -> G(P). With the last m
// residuals f_i = G(P_i) - P_i, the next iterate is
//   P <- proj_C(G(P_k) - dG gamma),  gamma = argmin |f_k - dF gamma|
// (dF, dG: differences of successive f and G(P)), projected into every
// contact's cone (P_n >= -f_a dt, |P_t| <= mu_s S, |P_r| <= mu_r l S) and the
// velocities rebuilt from it. A move is kept only if the next sweep's
// residual is below the last one; otherwise the history is cleared and the
// plain sweep is taken. The history is also cleared when the projection
// clips a contact (a status changes). The map is the proximal problem's
// sweep (proximal.hpp). Stops when an iteration changes the velocities by
// less than velocity_tol (relative, M-norm).
#include <cmath>
#include <deque>

#include <Eigen/Dense>

#include "../nlgs.hpp"
#include "anderson.hpp"
#include "solver.hpp"

namespace cemcd::detail {

namespace {

void gather(const std::vector<Contact>& contacts, std::vector<double>& x) {
  x.resize(3 * contacts.size());
  for (std::size_t k = 0; k < contacts.size(); ++k)
    for (int q = 0; q < 3; ++q) x[3 * k + q] = contacts[k].impulse[q];
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
  return s;
}

// P <- proj_C(x) for the contacts in the solve; returns how many were clipped.
std::size_t scatter_projected(const std::vector<double>& x, const std::vector<Constraint>& cs,
                              std::vector<Contact>& contacts, const SolveLaws& L) {
  std::size_t clipped = 0;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (cs[k].a < 0) continue;
    const ContactBounds b = contact_bounds(contacts[k], cs[k], L);
    double* P = contacts[k].impulse;
    double pn = x[3 * k], pt = x[3 * k + 1], pr = x[3 * k + 2];
    const double pn_c = std::max(pn, -b.fa);
    const double S = pn_c + b.fa;
    const double pt_c = std::clamp(pt, -b.mu * S, b.mu * S);
    const double pr_c = b.mur > 0.0 ? std::clamp(pr, -b.mur * S, b.mur * S) : 0.0;
    clipped += pn_c != pn || pt_c != pt || pr_c != pr;
    P[0] = pn_c;
    P[1] = pt_c;
    P[2] = pr_c;
  }
  return clipped;
}

}  // namespace

StepReport solve_anderson(const SolveInput& in) {
  WorldState& s = in.s;
  const SolverSettings& st = s.solver;
  StepReport rep;
  if (in.n_active == 0) {
    rep.converged = true;
    rep.velocity_estimate = 0.0;
    return rep;
  }
  if (!in.scratch.anderson) in.scratch.anderson = std::make_unique<AndersonScratch>();
  AndersonScratch& m = *in.scratch.anderson;
  m.dF.clear();
  m.dG.clear();
  const std::size_t depth = static_cast<std::size_t>(st.anderson_depth);
  ProximalProblem& prox = in.scratch.proximal;
  proximal_begin(prox, in.cs, s.disks.solver, st.proximal_stiffness);
  SolveProgress progress;
  double f_norm_prev = HUGE_VAL;
  bool have_prev = false, extrapolated = false;
  double change = HUGE_VAL;
  while (rep.iterations < st.max_iter) {
    gather(s.contacts, m.x);
    m.before = s.disks.solver;
    proximal_sweep(prox, s.contacts, in.cs, s.disks.solver, in.passes.laws);
    ++rep.iterations;
    progress.local_solves += static_cast<std::int64_t>(in.n_active);
    gather(s.contacts, m.g);
    m.f.resize(m.g.size());
    for (std::size_t k = 0; k < m.g.size(); ++k) m.f[k] = m.g[k] - m.x[k];
    const double f_norm = std::sqrt(dot(m.f, m.f));
    const double n2 = velocity_scale2(s.disks.solver, in.free_bodies);
    const double d2 = velocity_difference_norm2(s.disks.solver, m.before);
    change = n2 > 0.0 ? std::sqrt(d2 / n2) : 0.0;
    if (in.observer != nullptr) {
      progress.sweeps = rep.iterations;
      progress.estimate = change;
      in.observe(progress);
    }
    if (change <= st.velocity_tol) {
      rep.converged = true;
      break;
    }
    // The last move made things worse: back to the plain sweep it started from.
    if (extrapolated && f_norm > f_norm_prev) {
      m.dF.clear();
      m.dG.clear();
      have_prev = false;
      extrapolated = false;
      scatter_projected(m.g_prev, in.cs, s.contacts, in.passes.laws);
      in.rebuild_velocities();
      continue;
    }
    extrapolated = false;
    if (have_prev) {
      std::vector<double> df(m.f.size()), dg(m.g.size());
      for (std::size_t k = 0; k < m.f.size(); ++k) {
        df[k] = m.f[k] - m.f_prev[k];
        dg[k] = m.g[k] - m.g_prev[k];
      }
      m.dF.push_back(std::move(df));
      m.dG.push_back(std::move(dg));
      if (m.dF.size() > depth) {
        m.dF.pop_front();
        m.dG.pop_front();
      }
    }
    m.f_prev = m.f;
    m.g_prev = m.g;
    have_prev = true;
    f_norm_prev = f_norm;
    if (m.dF.empty()) continue;
    // gamma = argmin |f - dF gamma| by the normal equations (small, regularized).
    const int q = static_cast<int>(m.dF.size());
    Eigen::MatrixXd A(q, q);
    Eigen::VectorXd rhs(q);
    for (int i = 0; i < q; ++i) {
      rhs(i) = dot(m.dF[i], m.f);
      for (int j = 0; j <= i; ++j) A(i, j) = A(j, i) = dot(m.dF[i], m.dF[j]);
    }
    const double scale = A.diagonal().maxCoeff();
    if (!(scale > 0.0)) continue;
    A.diagonal().array() += 1e-12 * scale;
    const Eigen::VectorXd gamma = A.ldlt().solve(rhs);
    std::vector<double> next = m.g;
    for (int i = 0; i < q; ++i)
      for (std::size_t k = 0; k < next.size(); ++k) next[k] -= gamma(i) * m.dG[i][k];
    if (scatter_projected(next, in.cs, s.contacts, in.passes.laws) > 0) {
      m.dF.clear();
      m.dG.clear();
      have_prev = false;
    }
    in.rebuild_velocities();
    extrapolated = true;
  }
  rep.velocity_estimate = change;
  const NaturalMapResidual r = natural_map(&prox, s.contacts, in.cs, s.disks.solver, in.passes.laws);
  rep.residual_qm = r.rms;
  rep.residual_max = r.max;
  return rep;
}

}  // namespace cemcd::detail
