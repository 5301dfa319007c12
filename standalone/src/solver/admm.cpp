// solver.method = "admm" (the method is described in admm.hpp).
#include "admm.hpp"

#include <algorithm>
#include <cmath>

#include "../contact_law.hpp"
#include "../nlgs.hpp"
#include "solver.hpp"

namespace cemcd::detail {
namespace {

constexpr int kMaxFactorizations = 40;  // per step: the penalty changes at most 39 times
constexpr double kPenaltyStep = 3.0;    // factor of one penalty change
constexpr double kBalance = 16.0;      // squared ratio of the relative residuals that changes it (measured: 100 never did)

}  // namespace

std::size_t AdmmScratch::bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return sys.bytes() + b(R) + b(D) + b(q) + b(z) + b(y) + b(P) + b(c) + b(f) + b(hdv) + b(shift) + b(rhs) + b(dv) +
         b(at_check);
}

StepReport solve_admm(const SolveInput& in) {
  WorldState& s = in.s;
  const SolverSettings& st = s.solver;
  StepReport rep;
  if (in.n_active == 0) {
    rep.converged = true;
    rep.velocity_estimate = 0.0;
    return rep;
  }
  if (!in.scratch.admm) in.scratch.admm = std::make_unique<AdmmScratch>();
  AdmmScratch& m = *in.scratch.admm;
  std::vector<SolverBody>& bodies = s.disks.solver;
  std::vector<Contact>& contacts = s.contacts;
  const SolveLaws& L = in.passes.laws;
  const std::size_t nc = in.cs.size();
  const std::size_t rows = 3 * nc;
  ProximalProblem& prox = in.scratch.proximal;
  proximal_begin(prox, in.cs, bodies, st.proximal_stiffness);
  velocity_system_begin(m.sys, in.cs, bodies, s.disks.size());

  // Penalties, weights, the free local velocities, and the start: z the warm
  // start in its cones, y the multiplier that makes it a fixed point of the
  // z-step for the warm start's velocities.
  m.R.assign(rows, 0.0);
  m.D.assign(rows, 0.0);
  m.q.assign(rows, 0.0);
  m.z.assign(rows, 0.0);
  m.y.assign(rows, 0.0);
  m.P.assign(rows, 0.0);
  m.c.assign(rows, 0.0);
  m.f.assign(rows, 0.0);
  m.shift.assign(nc, 0.0);
  // The penalty at which ADMM converges fastest on a quadratic problem is
  // about the geometric mean of its Hessian's extreme eigenvalues: here W_jj
  // and Gamma_jj = W_jj / proximal_stiffness, so W_jj / sqrt(proximal_stiffness)
  // (measured: docs/solver.md, "admm").
  const double penalty0 = st.admm_penalty / std::sqrt(st.proximal_stiffness);
  std::vector<ContactBounds> bounds(nc);
  std::vector<std::uint8_t> roll(nc, 0);
  for (std::size_t k = 0; k < nc; ++k) {
    const Constraint& c = in.cs[k];
    if (c.a < 0) continue;
    const SolverBody& A = bodies[c.a];
    const SolverBody& B = bodies[c.b];
    const LocalW W = delassus(A, B, c.nx, c.ny, A.r, B.r);
    bounds[k] = contact_bounds(contacts[k], c, L);
    roll[k] = bounds[k].mur > 0.0;
    const double wjj[3] = {W.nn, W.tt, W.rr};
    for (int j = 0; j < 3; ++j) {
      if (j == 2 && !roll[k]) continue;
      m.R[3 * k + j] = penalty0 * wjj[j];
      m.D[3 * k + j] = 1.0 / (m.R[3 * k + j] + prox.gamma[3 * k + j]);
    }
    local_velocity_of(contacts[k], c, in.free_bodies, L, &m.q[3 * k]);
    double* z = &m.z[3 * k];
    for (int j = 0; j < 3; ++j) z[j] = contacts[k].impulse[j];
    project_cone(z, &m.R[3 * k], bounds[k].fa, bounds[k].mu, bounds[k].mur, roll[k]);
  }
  std::vector<ConeMetric> metric(nc);
  auto update_metrics = [&] {
    for (std::size_t k = 0; k < nc; ++k)
      if (in.cs[k].a >= 0)
        metric[k] = cone_metric(&m.R[3 * k], bounds[k].fa, bounds[k].mu, bounds[k].mur, roll[k]);
  };
  update_metrics();
  if (!velocity_system_factorize(m.sys, in.cs, m.D)) return rep;
  ++rep.factorizations;
  // The impulses z into the contacts, and the velocities that go with them.
  auto take_z = [&] {
    for (std::size_t k = 0; k < nc; ++k)
      if (in.cs[k].a >= 0)
        for (int j = 0; j < 3; ++j) contacts[k].impulse[j] = m.z[3 * k + j];
    in.rebuild_velocities();
  };
  take_z();
  for (std::size_t k = 0; k < nc; ++k) {
    const Constraint& c = in.cs[k];
    if (c.a < 0) continue;
    double u[3];
    local_velocity_of(contacts[k], c, bodies, L, u);
    for (int j = 0; j < 3; ++j) u[j] += prox.gamma[3 * k + j] * (m.z[3 * k + j] - prox.warm[3 * k + j]);
    m.shift[k] = bounds[k].mu * std::abs(u[1]) + (roll[k] ? bounds[k].mur * std::abs(u[2]) : 0.0);
    u[0] += m.shift[k];
    for (int j = 0; j < 3; ++j)
      if (m.R[3 * k + j] > 0.0) m.y[3 * k + j] = -u[j] / m.R[3 * k + j];
  }
  m.rhs.assign(m.sys.dofs, 0.0);
  m.dv.assign(m.sys.dofs, 0.0);
  m.at_check = bodies;

  const double alpha = st.admm_relaxation;
  SolveProgress progress;
  progress.factorizations = rep.factorizations;
  // A convergence check of the present impulses and velocities (consistent:
  // after take_z(), or in the polish): the natural-map residual against tol /
  // tol_max, the estimate from the velocity change since the last check.
  auto check = [&] {
    const NaturalMapResidual r = natural_map(&prox, contacts, in.cs, bodies, L);
    rep.residual_qm = r.rms;
    rep.residual_max = r.max;
    rep.converged = r.rms <= st.tol && r.max <= st.tol_max;
    const double n2 = velocity_scale2(bodies, in.free_bodies);
    const double d2 = velocity_difference_norm2(bodies, m.at_check);
    rep.velocity_estimate = n2 > 0.0 ? std::sqrt(d2 / n2) : std::sqrt(d2);
    m.at_check = bodies;
    progress.sweeps = rep.iterations;
    progress.solves = rep.solves;
    progress.estimate = rep.velocity_estimate;
    in.observe(progress);
  };
  double penalty = penalty0, primal2 = 0.0, dual2 = 0.0, z2 = 0.0, y2 = 0.0;
  const int admm_end = std::min(st.max_iter, st.admm_iterations);
  while (!rep.converged && rep.iterations < admm_end) {
    if (st.admm_adapt_every <= 0) primal2 = dual2 = z2 = y2 = 0.0;
    // P-step.
    for (std::size_t i = 0; i < rows; ++i) {
      if (m.D[i] == 0.0) {
        m.c[i] = m.f[i] = 0.0;
        continue;
      }
      m.c[i] = m.R[i] * (m.z[i] - m.y[i]) + prox.gamma[i] * prox.warm[i] - m.q[i];
      if (i % 3 == 0) m.c[i] -= m.shift[i / 3];
      m.f[i] = m.D[i] * m.c[i];
    }
    std::fill(m.rhs.begin(), m.rhs.end(), 0.0);
    add_rows_transposed(m.sys, in.cs, m.f, m.rhs);
    Eigen::Map<const Eigen::VectorXd> rhs(m.rhs.data(), m.sys.dofs);
    Eigen::Map<Eigen::VectorXd> dv(m.dv.data(), m.sys.dofs);
    dv = m.sys.ldlt.solve(rhs);
    ++rep.solves;
    rows_times(m.sys, in.cs, m.dv, m.hdv);
    // Shift, z-step and y-step, contact by contact.
    for (std::size_t k = 0; k < nc; ++k) {
      if (in.cs[k].a < 0) continue;
      double x[3], u_t = 0.0, u_r = 0.0;
      for (int j = 0; j < 3; ++j) {
        const std::size_t i = 3 * k + j;
        if (m.D[i] == 0.0) {
          x[j] = 0.0;
          continue;
        }
        m.P[i] = m.D[i] * (m.c[i] - m.hdv[i]);
        const double u = m.q[i] + m.hdv[i] + prox.gamma[i] * (m.P[i] - prox.warm[i]);
        if (j == 1) u_t = u;
        if (j == 2) u_r = u;
        x[j] = alpha * m.P[i] + (1.0 - alpha) * m.z[i] + m.y[i];
      }
      m.shift[k] = bounds[k].mu * std::abs(u_t) + (roll[k] ? bounds[k].mur * std::abs(u_r) : 0.0);
      double zn[3] = {x[0], x[1], x[2]};
      project_cone(zn, metric[k]);
      for (int j = 0; j < 3; ++j) {
        const std::size_t i = 3 * k + j;
        if (m.D[i] == 0.0) continue;
        const double dp = m.P[i] - zn[j], dz = zn[j] - m.z[i];
        primal2 += m.R[i] * dp * dp;
        dual2 += m.R[i] * dz * dz;
        z2 += m.R[i] * zn[j] * zn[j];
        y2 += m.R[i] * (x[j] - zn[j]) * (x[j] - zn[j]);
        m.y[i] = x[j] - zn[j];
        m.z[i] = zn[j];
      }
    }
    ++rep.iterations;
    // Residual balancing (Boyd et al. 2011, Sec. 3.4.1): a primal residual
    // (P - z) ten times the dual one (the change of z) asks for a larger
    // penalty, the converse for a smaller; y, scaled by the penalty, follows.
    if (st.admm_adapt_every > 0 && rep.iterations % st.admm_adapt_every == 0 && rep.factorizations < kMaxFactorizations) {
      double tau = 1.0;
      // Each relative to its own scale (Boyd's stopping tolerances): |P - z| / |z| and |dz| / |y|.
      const double rp = primal2 * y2, rd = dual2 * z2;
      if (rp > kBalance * rd) tau = kPenaltyStep;
      if (rd > kBalance * rp) tau = 1.0 / kPenaltyStep;
      if (tau != 1.0) {
        penalty *= tau;
        for (std::size_t i = 0; i < rows; ++i) {
          if (m.D[i] == 0.0) continue;
          m.R[i] *= tau;
          m.y[i] /= tau;
          m.D[i] = 1.0 / (m.R[i] + prox.gamma[i]);
        }
        update_metrics();
        if (!velocity_system_factorize(m.sys, in.cs, m.D)) break;
        ++rep.factorizations;
        progress.factorizations = rep.factorizations;
      }
    }
    if (st.admm_adapt_every > 0 && rep.iterations % st.admm_adapt_every == 0) primal2 = dual2 = z2 = y2 = 0.0;
    progress.local_solves += static_cast<std::int64_t>(in.n_active);
    if (rep.iterations == 1 || rep.iterations % st.check_every == 0 || rep.iterations == admm_end) {
      take_z();
      check();
    }
  }
  take_z();
  // The polish: proximal sweeps (local exact solves) from the ADMM's iterate,
  // to tol / tol_max or max_iter iterations in all.
  while (!rep.converged && rep.iterations < st.max_iter) {
    proximal_sweep(prox, contacts, in.cs, bodies, L);
    ++rep.iterations;
    progress.local_solves += static_cast<std::int64_t>(in.n_active);
    if (rep.iterations % st.check_every == 0 || rep.iterations == st.max_iter) check();
  }
  count_statuses(in, rep);
  return rep;
}

}  // namespace cemcd::detail
