// solver.method = "nlgs": sweeps until the convergence check passes (tol on
// the quadratic mean, tol_max on the largest impulse change) or max_iter,
// optionally following a steady drift (solver.extrapolate). The loop that
// World::step() ran before the methods were split: the same bits.
#include <algorithm>
#include <cmath>

#include "solver.hpp"

namespace cemcd::detail {

void record_check(const Residual& r, StepReport& rep) {
  rep.residual_qm = r.qm;
  rep.residual_max = r.max;
  rep.n_open = r.open;
  rep.n_stick = r.stick;
  rep.n_slide = r.slide;
  rep.n_roll = r.roll;
}

double velocity_scale2(const std::vector<SolverBody>& v, const std::vector<SolverBody>& v_free) {
  return std::max(velocity_norm2(v), velocity_difference_norm2(v, v_free));
}

double velocity_difference_norm2(const std::vector<SolverBody>& a, const std::vector<SolverBody>& b) {
  double e = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const SolverBody& x = a[k];
    const double dx = x.vx - b[k].vx, dy = x.vy - b[k].vy, dw = x.w - b[k].w;
    if (x.imx > 0.0) e += (dx * dx) / x.imx;
    if (x.imy > 0.0) e += (dy * dy) / x.imy;
    if (x.iI > 0.0) e += (dw * dw) / x.iI;
  }
  return e;
}

StepReport solve_nlgs(const SolveInput& in) {
  WorldState& s = in.s;
  const SolverSettings& st = s.solver;
  const Passes& passes = in.passes;
  StepReport rep;
  const bool follow = st.extrapolate > 0.0;
  DriftState& drift = in.scratch.drift;
  if (in.n_active == 0) rep.converged = true;
  if (follow) drift_begin(drift, s.contacts.size());
  SolveProgress progress;
  // The velocities at the last check: the change between two checks, per
  // sweep, and its ratio to the change before (q, the contraction per
  // sweep) give the error estimate of the geometric tail, change x q / (1 - q).
  // Reported only (velocity_estimate); the stopping rule stays tol / tol_max.
  std::vector<SolverBody>& at_check = in.scratch.nlgs_at_check;
  at_check = s.disks.solver;
  int last_check = 0;
  double per_sweep_before = -1.0;
  while (!rep.converged && rep.iterations < st.max_iter) {
    passes.sweep();
    ++rep.iterations;
    if (rep.iterations == 1 || rep.iterations % st.check_every == 0 || rep.iterations == st.max_iter) {
      const Residual r = passes.check();
      record_check(r, rep);
      rep.converged = r.qm <= st.tol && r.max <= st.tol_max;
      const double scale2 = velocity_scale2(s.disks.solver, in.free_bodies);
      const double change = scale2 > 0.0 ? std::sqrt(velocity_difference_norm2(s.disks.solver, at_check) / scale2) : 0.0;
      const double per_sweep = change / static_cast<double>(rep.iterations - last_check);
      if (per_sweep_before > 0.0) {
        const double q = per_sweep / per_sweep_before;
        rep.velocity_estimate = q < 1.0 ? per_sweep * q / (1.0 - q) : HUGE_VAL;
      }
      per_sweep_before = per_sweep;
      last_check = rep.iterations;
      at_check = s.disks.solver;
    }
    if (in.observer != nullptr) {
      progress.sweeps = rep.iterations;
      progress.local_solves += static_cast<std::int64_t>(in.n_active);
      progress.estimate = rep.velocity_estimate;
      in.observe(progress);
    }
    if (follow && !rep.converged &&
        follow_drift(drift, rep.iterations, s.contacts, in.cs, passes.laws, st.extrapolate, passes.parts)) {
      in.rebuild_velocities();  // velocities consistent with the moved impulses
    }
  }
  if (follow) {
    rep.drift_moves = drift.moves;
    rep.drift_sweeps = drift.sweeps_skipped;
  }
  return rep;
}

StepReport solve_proximal_nlgs(const SolveInput& in) {
  WorldState& s = in.s;
  const SolverSettings& st = s.solver;
  StepReport rep;
  ProximalProblem& prox = in.scratch.proximal;
  proximal_begin(prox, in.cs, s.disks.solver, st.proximal_stiffness);
  if (in.n_active == 0) rep.converged = true;
  SolveProgress progress;
  while (!rep.converged && rep.iterations < st.max_iter) {
    proximal_sweep(prox, s.contacts, in.cs, s.disks.solver, in.passes.laws);
    ++rep.iterations;
    progress.local_solves += static_cast<std::int64_t>(in.n_active);
    if (rep.iterations == 1 || rep.iterations % st.check_every == 0 || rep.iterations == st.max_iter) {
      const NaturalMapResidual r = natural_map(&prox, s.contacts, in.cs, s.disks.solver, in.passes.laws);
      rep.residual_qm = r.rms;
      rep.residual_max = r.max;
      rep.converged = r.rms <= st.tol && r.max <= st.tol_max;
    }
    if (in.observer != nullptr) {
      progress.sweeps = rep.iterations;
      progress.estimate = rep.residual_qm;
      in.observe(progress);
    }
  }
  return rep;
}

}  // namespace cemcd::detail

namespace cemcd {

double velocity_norm2(const std::vector<SolverBody>& bodies) {
  double e = 0.0;
  for (const SolverBody& b : bodies) {
    if (b.imx > 0.0) e += (b.vx * b.vx) / b.imx;
    if (b.imy > 0.0) e += (b.vy * b.vy) / b.imy;
    if (b.iI > 0.0) e += (b.w * b.w) / b.iI;
  }
  return e;
}

}  // namespace cemcd
