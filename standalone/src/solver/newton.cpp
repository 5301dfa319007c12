// solver.method = "newton" (the method is described in newton.hpp).
#include "newton.hpp"

#include <algorithm>
#include <cmath>

#include "../contact_law.hpp"
#include "../nlgs.hpp"
#include "solver.hpp"

namespace cemcd::detail {
namespace {

// K = M + sum over the free rows of D_j h_j h_j^T (D_j = 1 / Gamma_jj), factorized.
bool factorize(NewtonScratch& m, const SolveInput& in) {
  const std::vector<double>& gamma = in.scratch.proximal.gamma;
  m.weight.assign(m.free.size(), 0.0);
  for (std::size_t j = 0; j < m.free.size(); ++j)
    if (m.free[j]) m.weight[j] = 1.0 / gamma[j];
  const bool ok = velocity_system_factorize(m.sys, in.cs, m.weight);
  m.free_factored = m.free;
  return ok;
}

// The box of this Tresca problem, per row: [lo, hi] (hi = +inf for the normal).
struct Box {
  double lo, hi;
};
Box box_of(const NewtonScratch& m, std::size_t k, int j, const ContactBounds& b, const double* S_of = nullptr) {
  const double S = S_of != nullptr ? S_of[k] : m.S_bar[k];
  if (j == 0) return {-b.fa, HUGE_VAL};
  const double lim = (j == 1 ? b.mu : b.mur) * S;
  return {-lim, lim};
}

// The gradient of the Tresca problem's objective, u~ = u + Gamma (P - P_w),
// per row (3 per contact), from the present velocities.
void gradient(NewtonScratch& m, const SolveInput& in) {
  const std::vector<Contact>& contacts = in.s.contacts;
  const ProximalProblem& prox = in.scratch.proximal;
  m.g.assign(3 * in.cs.size(), 0.0);
  for (std::size_t k = 0; k < in.cs.size(); ++k) {
    const Constraint& c = in.cs[k];
    if (c.a < 0) continue;
    double* u = &m.g[3 * k];
    local_velocity_of(contacts[k], c, in.s.disks.solver, in.passes.laws, u);
    for (int j = 0; j < 3; ++j) u[j] += prox.gamma[3 * k + j] * (contacts[k].impulse[j] - prox.warm[3 * k + j]);
  }
}

// The objective f(P) = 1/2 |v - v_f|_M^2 + q . P + 1/2 (P - P_w) Gamma (P - P_w)
// (q: the local velocities at v_f with their biases), at the present
// impulses and velocities (v = v_f + M^-1 H^T P).
double objective(const NewtonScratch& m, const SolveInput& in) {
  const std::vector<Contact>& contacts = in.s.contacts;
  const ProximalProblem& prox = in.scratch.proximal;
  double f = 0.5 * velocity_difference_norm2(in.s.disks.solver, in.free_bodies);
  for (std::size_t k = 0; k < in.cs.size(); ++k) {
    if (in.cs[k].a < 0) continue;
    const double* P = contacts[k].impulse;
    for (int j = 0; j < 3; ++j) {
      const double d = P[j] - prox.warm[3 * k + j];
      f += m.q[3 * k + j] * P[j] + 0.5 * prox.gamma[3 * k + j] * d * d;
    }
  }
  return f;
}

// The largest projected-gradient step of the proximal problem itself (the
// friction bounds from the present S) and the mean normal impulse: zero
// exactly at its solution.
std::pair<double, double> coulomb_step(NewtonScratch& m, const SolveInput& in) {
  const std::vector<Contact>& contacts = in.s.contacts;
  const std::vector<SolverBody>& bodies = in.s.disks.solver;
  const ProximalProblem& prox = in.scratch.proximal;
  const std::size_t nc = in.cs.size();
  gradient(m, in);
  std::vector<double> S(nc, 0.0);
  double w = 0.0, p_sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < nc; ++k) {
    const Constraint& c = in.cs[k];
    if (c.a < 0) continue;
    const ContactBounds b = contact_bounds(contacts[k], c, in.passes.laws);
    S[k] = std::max(contacts[k].impulse[0] + b.fa, 0.0);
    const LocalW W = delassus(bodies[c.a], bodies[c.b], c.nx, c.ny, bodies[c.a].r, bodies[c.b].r);
    const double wjj[3] = {W.nn + prox.gamma[3 * k], W.tt + prox.gamma[3 * k + 1], W.rr + prox.gamma[3 * k + 2]};
    for (int j = 0; j < 3; ++j) {
      const Box bx = box_of(m, k, j, b, S.data());
      const double P = contacts[k].impulse[j];
      if (wjj[j] > 0.0) w = std::max(w, std::abs(std::clamp(P - m.g[3 * k + j] / wjj[j], bx.lo, bx.hi) - P));
    }
    p_sum += std::abs(contacts[k].impulse[0]);
    ++n;
  }
  return {w, p_sum / static_cast<double>(std::max<std::size_t>(1, n))};
}

void gather_impulses(const std::vector<Contact>& contacts, std::vector<double>& p) {
  p.resize(3 * contacts.size());
  for (std::size_t k = 0; k < contacts.size(); ++k)
    for (int q = 0; q < 3; ++q) p[3 * k + q] = contacts[k].impulse[q];
}

}  // namespace

// solver.hpp
void count_statuses(const SolveInput& in, StepReport& rep) {
  for (std::size_t k = 0; k < in.cs.size(); ++k) {
    if (in.cs[k].a < 0) continue;
    const ContactBounds b = contact_bounds(in.s.contacts[k], in.cs[k], in.passes.laws);
    const double* P = in.s.contacts[k].impulse;
    const double S = P[0] + b.fa;
    if (!(S > 1e-12 * (b.fa + std::abs(P[0])))) {
      ++rep.n_open;
    } else if (std::abs(P[1]) >= (1.0 - 1e-9) * b.mu * S) {
      ++rep.n_slide;
    } else if (b.mur > 0.0 && std::abs(P[2]) >= (1.0 - 1e-9) * b.mur * S) {
      ++rep.n_roll;
    } else {
      ++rep.n_stick;
    }
  }
}

std::size_t NewtonScratch::bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return sys.bytes() + b(free) + b(free_factored) + b(weight) + b(rhs) + b(dv) + b(g) + b(q) + b(d) + b(S_bar) +
         b(p_start) + b(v_start);
}

StepReport solve_newton(const SolveInput& in) {
  WorldState& s = in.s;
  const SolverSettings& st = s.solver;
  StepReport rep;
  if (in.n_active == 0) {
    rep.converged = true;
    rep.velocity_estimate = 0.0;
    return rep;
  }
  if (!in.scratch.newton) in.scratch.newton = std::make_unique<NewtonScratch>();
  NewtonScratch& m = *in.scratch.newton;
  std::vector<SolverBody>& bodies = s.disks.solver;
  std::vector<Contact>& contacts = s.contacts;
  const SolveLaws& L = in.passes.laws;
  const std::size_t nc = in.cs.size();

  // The pattern follows the contact list and the bodies' degrees of freedom.
  velocity_system_begin(m.sys, in.cs, bodies, s.disks.size());
  ProximalProblem& prox = in.scratch.proximal;
  proximal_begin(prox, in.cs, bodies, st.proximal_stiffness);
  m.rhs.assign(m.sys.dofs, 0.0);
  m.dv.assign(m.sys.dofs, 0.0);
  m.free.assign(3 * nc, 0);
  // q: the local velocities at the free velocities (the objective's linear term).
  m.q.assign(3 * nc, 0.0);
  for (std::size_t k = 0; k < nc; ++k)
    if (in.cs[k].a >= 0) local_velocity_of(contacts[k], in.cs[k], in.free_bodies, L, &m.q[3 * k]);

  SolveProgress progress;
  auto observe = [&](double estimate) {
    if (in.observer == nullptr) return;
    progress.sweeps = rep.iterations;
    progress.solves = rep.solves;
    progress.factorizations = rep.factorizations;
    progress.estimate = estimate;
    in.observe(progress);
  };
  for (int k = 0; k < st.newton_sweeps && rep.iterations < st.max_iter; ++k) {
    proximal_sweep(prox, contacts, in.cs, bodies, L);
    ++rep.iterations;
    progress.local_solves += static_cast<std::int64_t>(in.n_active);
    observe(HUGE_VAL);
  }

  double change = HUGE_VAL;  // relative M-norm of the last accepted step's velocity change
  m.S_bar.assign(nc, 0.0);
  int outer = 0;
  while (rep.solves < st.newton_max_solves && outer < st.newton_max_solves) {
    // Outer: the friction bounds from the present normal impulses (Tresca).
    double s_moved = 0.0, s_scale = 0.0;
    for (std::size_t k = 0; k < nc; ++k) {
      if (in.cs[k].a < 0) continue;
      const ContactBounds b = contact_bounds(contacts[k], in.cs[k], L);
      const double S = std::max(contacts[k].impulse[0] + b.fa, 0.0);
      s_moved = std::max(s_moved, std::abs(S - m.S_bar[k]));
      s_scale = std::max(s_scale, S);
      // Half of the change (measured on coh_steady_400: the undamped
      // bounds oscillate, 0.2 creeps; docs/solver.md).
      m.S_bar[k] = outer == 0 ? S : m.S_bar[k] + 0.5 * (S - m.S_bar[k]);
    }
    // Project into the new boxes (the friction bound may have shrunk).
    for (std::size_t k = 0; k < nc; ++k) {
      if (in.cs[k].a < 0) continue;
      const ContactBounds b = contact_bounds(contacts[k], in.cs[k], L);
      for (int j = 1; j < 3; ++j) {
        const Box bx = box_of(m, k, j, b);
        contacts[k].impulse[j] = std::clamp(contacts[k].impulse[j], bx.lo, bx.hi);
      }
    }
    in.rebuild_velocities();
    if (outer > 0) {
      const auto [w, p_mean] = coulomb_step(m, in);
      if (w <= 1e-10 * p_mean || (s_moved <= 1e-12 * s_scale && change <= st.velocity_tol)) {
        rep.converged = true;
        break;
      }
    }
    ++outer;
    // Inner: projected Newton (Bertsekas) on the strictly convex box QP.
    for (int inner = 0; inner < 50 && rep.solves < st.newton_max_solves; ++inner) {
      gradient(m, in);
      // The epsilon-active set: rows at (within eps of) a bound with the gradient pushing out.
      double w = 0.0, p_mean = 0.0;
      std::size_t n_loaded = 0;
      for (std::size_t k = 0; k < nc; ++k) {
        if (in.cs[k].a < 0) continue;
        const ContactBounds b = contact_bounds(contacts[k], in.cs[k], L);
        const SolverBody& A = bodies[in.cs[k].a];
        const SolverBody& B = bodies[in.cs[k].b];
        const LocalW W = delassus(A, B, in.cs[k].nx, in.cs[k].ny, A.r, B.r);
        const double wjj[3] = {W.nn + prox.gamma[3 * k], W.tt + prox.gamma[3 * k + 1], W.rr + prox.gamma[3 * k + 2]};
        for (int j = 0; j < 3; ++j) {
          const Box bx = box_of(m, k, j, b);
          const double P = contacts[k].impulse[j];
          const double step = wjj[j] > 0.0 ? std::clamp(P - m.g[3 * k + j] / wjj[j], bx.lo, bx.hi) - P : 0.0;
          w = std::max(w, std::abs(step));
        }
        p_mean += std::abs(contacts[k].impulse[0]);
        ++n_loaded;
      }
      p_mean /= std::max<std::size_t>(1, n_loaded);
      const double eps = std::min(w, 1e-3 * p_mean);
      for (std::size_t k = 0; k < nc; ++k) {
        const Constraint& c = in.cs[k];
        for (int j = 0; j < 3; ++j) m.free[3 * k + j] = 0;
        if (c.a < 0) continue;
        const ContactBounds b = contact_bounds(contacts[k], c, L);
        for (int j = 0; j < 3; ++j) {
          const Box bx = box_of(m, k, j, b);
          const double P = contacts[k].impulse[j], gj = m.g[3 * k + j];
          const bool at_lo = P <= bx.lo + eps && gj > 0.0;
          const bool at_hi = P >= bx.hi - eps && gj < 0.0;
          m.free[3 * k + j] = !(at_lo || at_hi || bx.hi <= bx.lo) && prox.gamma[3 * k + j] > 0.0;
        }
      }
      if (w <= 1e-10 * p_mean) {  // this Tresca problem is solved (to round-off: see below)
        if (inner == 0) change = 0.0;  // ... where the last one ended: no step was needed
        break;
      }
      if (!m.sys.factorized || m.free != m.free_factored) {
        ++rep.factorizations;
        if (!factorize(m, in)) break;
      }
      // Newton on the free rows: (M + H_F^T D_F H_F) dv = -H_F^T D_F g_F,
      // d_F = -D_F (g_F + H_F dv); the held rows do not move.
      std::fill(m.rhs.begin(), m.rhs.end(), 0.0);
      m.f.assign(3 * nc, 0.0);
      for (std::size_t j = 0; j < 3 * nc; ++j)
        if (m.free[j]) m.f[j] = -m.g[j] / prox.gamma[j];
      add_rows_transposed(m.sys, in.cs, m.f, m.rhs);
      Eigen::Map<const Eigen::VectorXd> rhs(m.rhs.data(), m.sys.dofs);
      Eigen::Map<Eigen::VectorXd> dv(m.dv.data(), m.sys.dofs);
      dv = m.sys.ldlt.solve(rhs);
      ++rep.solves;
      m.d.assign(3 * nc, 0.0);
      for (std::size_t k = 0; k < nc; ++k) {
        const Constraint& c = in.cs[k];
        if (c.a < 0) continue;
        const Rows R = rows_of(c, bodies[c.a], bodies[c.b]);
        int g[6];
        slot_dofs(m.sys, c, g);
        for (int j = 0; j < 3; ++j) {
          if (!m.free[3 * k + j]) {
            // An (epsilon-)active row moves down its scaled gradient onto its bound (Bertsekas).
            const SolverBody& A = bodies[c.a];
            const SolverBody& B = bodies[c.b];
            const LocalW W = delassus(A, B, c.nx, c.ny, A.r, B.r);
            const double wjj = (j == 0 ? W.nn : j == 1 ? W.tt : W.rr) + prox.gamma[3 * k + j];
            m.d[3 * k + j] = wjj > 0.0 ? -m.g[3 * k + j] / wjj : 0.0;
            continue;
          }
          double hdv = 0.0;
          for (int p = 0; p < 6; ++p)
            if (g[p] >= 0) hdv += R.h[j][p] * m.dv[g[p]];
          m.d[3 * k + j] = -(m.g[3 * k + j] + hdv) / prox.gamma[3 * k + j];
        }
      }
      // Armijo along the projected arc P(theta) = proj(P + theta d).
      const double f0 = objective(m, in);
      gather_impulses(contacts, m.p_start);
      m.v_start = bodies;
      double theta = 1.0;
      bool accepted = false;
      for (int trial = 0; trial < 30; ++trial, theta *= 0.5) {
        double descent = 0.0;
        for (std::size_t k = 0; k < nc; ++k) {
          if (in.cs[k].a < 0) continue;
          const ContactBounds b = contact_bounds(contacts[k], in.cs[k], L);
          for (int j = 0; j < 3; ++j) {
            const Box bx = box_of(m, k, j, b);
            const double p0 = m.p_start[3 * k + j];
            const double p = std::clamp(p0 + theta * m.d[3 * k + j], bx.lo, bx.hi);
            contacts[k].impulse[j] = p;
            descent += m.g[3 * k + j] * (p - p0);
          }
        }
        in.rebuild_velocities();
        const double f1 = objective(m, in);
        progress.local_solves += static_cast<std::int64_t>(in.n_active);
        if (f1 - f0 <= 1e-4 * descent) {
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        // No decrease the objective's round-off can see (its terms are ~
        // 1e16 times the decrease of a step of ~1e-8 of the mean impulse):
        // back to the start of the search, which is then the solution.
        for (std::size_t k = 0; k < nc; ++k)
          for (int q = 0; q < 3; ++q) contacts[k].impulse[q] = m.p_start[3 * k + q];
        bodies = m.v_start;
        if (w <= 1e-8 * p_mean && inner == 0) change = 0.0;
        break;
      }
      const double n2 = velocity_scale2(bodies, in.free_bodies);
      const double d2 = velocity_difference_norm2(bodies, m.v_start);
      change = n2 > 0.0 ? std::sqrt(d2 / n2) : std::sqrt(d2);
      observe(change);
      // A step cut a thousand times is round-off's, not Newton's: the QP is
      // solved as far as double precision can tell.
      if (theta < 1e-3) break;
    }
  }
  rep.velocity_estimate = rep.converged ? change : HUGE_VAL;
  const NaturalMapResidual r = natural_map(&prox, contacts, in.cs, bodies, L);
  rep.residual_qm = r.rms;
  rep.residual_max = r.max;
  count_statuses(in, rep);
  return rep;
}

}  // namespace cemcd::detail
