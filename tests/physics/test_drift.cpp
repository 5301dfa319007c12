// Following a steady NLGS drift (solver.extrapolate, src/extrapolate.hpp):
// fewer sweeps in shear, and a solution as close to the converged one at the
// same tolerance (its exact static forces: Static.StackUnderGravity...).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cemcd/protocol.hpp"
#include "cemcd/sample.hpp"
#include "helpers.hpp"

using namespace cemcd;
using namespace cemcd::test;

namespace {

// A fully bonded 400-disk lattice packing confined at sigma* = 0.02 and
// sheared to gamma = 0.004 (plain NLGS), the studies' tolerance.
struct Sheared {
  WorldState state;
  ProtocolState protocol;
  StageProgress progress;
  StageSpec spec;
};

Sheared sheared_sample() {
  WorldDef def = lattice_packing(400, 3);
  def.solver.tol = 1e-5;
  def.solver.tol_max = 1e-3;
  def.solver.max_iter = 3000;
  World w(def);
  const ProtocolLaws laws;
  ProtocolState ps;
  StageSpec conf;
  conf.kind = StageKind::Confine;
  conf.sigma_star = 0.02;
  conf.max_time = 2.0;
  run_stage(w, conf, laws, ps);
  Sheared out;
  out.spec.kind = StageKind::Shear;
  out.spec.sigma_star = 0.02;
  out.spec.gamma_max = 1.0;
  out.progress = begin_stage(w, out.spec, laws, ps);
  while (stage_gamma(w, out.progress) < 0.004) advance_stage(w, out.spec, laws, out.progress);
  out.state = w.state();
  out.protocol = ps;
  return out;
}

World with_solver(const WorldState& s, double tol, int max_iter, double extrapolate) {
  World w{WorldState(s)};
  SolverSettings st = s.solver;
  st.tol = tol;
  st.tol_max = 100.0 * tol;
  st.max_iter = max_iter;
  st.extrapolate = extrapolate;
  w.set_solver(st);
  return w;
}

// |v - v_ref| / |v_ref| over the disks (rotations as r w).
double velocity_error(const World& a, const World& ref) {
  const auto da = a.disks(), dr = ref.disks();
  double e2 = 0.0, n2 = 0.0;
  for (std::size_t k = 0; k < dr.size(); ++k) {
    const double ex = da[k].vx - dr[k].vx, ey = da[k].vy - dr[k].vy, ew = (da[k].w - dr[k].w) * dr[k].r;
    e2 += ex * ex + ey * ey + ew * ew;
    n2 += dr[k].vx * dr[k].vx + dr[k].vy * dr[k].vy + dr[k].w * dr[k].w * dr[k].r * dr[k].r;
  }
  return std::sqrt(e2 / n2);
}

}  // namespace

TEST(Drift, ShearStepIsCloserToTheConvergedSolutionInFewerSweeps) {
  const Sheared s = sheared_sample();
  // One step from the same state: a reference solved far beyond the
  // studies' tolerance, then plain and drift-following NLGS at tol 1e-5.
  World ref = with_solver(s.state, 1e-9, 100000, 0.0);
  World plain = with_solver(s.state, 1e-5, 3000, 0.0);
  World drift = with_solver(s.state, 1e-5, 3000, 200.0);
  const StepReport r_ref = ref.step();
  const StepReport r_plain = plain.step();
  const StepReport r_drift = drift.step();
  const double e_plain = velocity_error(plain, ref), e_drift = velocity_error(drift, ref);
  std::printf("sweeps: reference %d, plain %d, drift %d (%d moves standing for %.0f sweeps); "
              "velocity error vs reference: plain %.5f, drift %.5f\n",
              r_ref.iterations, r_plain.iterations, r_drift.iterations, r_drift.drift_moves,
              r_drift.drift_sweeps, e_plain, e_drift);
  EXPECT_GT(r_drift.drift_moves, 0);
  EXPECT_LT(r_drift.iterations, r_plain.iterations);
  EXPECT_LT(e_drift, 1.05 * e_plain);  // as close as the plain NLGS (measured: 0.2952 vs 0.2954)
}

TEST(Drift, ShearTakesFewerSweepsPerStep) {
  const Sheared s = sheared_sample();
  const ProtocolLaws laws;
  long sweeps[2] = {0, 0};
  int unconverged[2] = {0, 0};
  const double follow[2] = {0.0, 200.0};
  for (int v = 0; v < 2; ++v) {
    World w = with_solver(s.state, 1e-5, 3000, follow[v]);
    StageProgress p = s.progress;
    for (int k = 0; k < 30; ++k) {
      advance_stage(w, s.spec, laws, p);
      sweeps[v] += w.last_report().iterations;
      unconverged[v] += !w.last_report().converged;
    }
  }
  std::printf("30 shear steps: plain %ld sweeps (%d at the cap), drift followed %ld (%d at the cap)\n", sweeps[0],
              unconverged[0], sweeps[1], unconverged[1]);
  EXPECT_LT(sweeps[1], sweeps[0] / 2);
  EXPECT_LE(unconverged[1], unconverged[0]);
}
