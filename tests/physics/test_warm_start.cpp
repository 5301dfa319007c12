// solver.warm_start: the fraction of the last step's impulses the NLGS
// starts from. A self-stress (forces the load does not need, allowed by a
// hyperstatic rigid system) is carried unchanged by the full warm start and
// decays as w^steps with w < 1; forces the load needs are the same
// (test_static.cpp: the stack, with w = 0.9, 0.5, 0).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "helpers.hpp"

using namespace cemcd;
using namespace cemcd::test;

namespace {

// Disk 0 (free) between two fixed disks touching it on a horizontal line,
// no gravity. The two normal forces are any pair f_left = f_right >= 0: the
// system is hyperstatic. Disk 0 hits one of them at speed v: the impact
// impulse m v stops it in the first step. The warm start of the second step
// (w m v) pushes it back towards the other one; when Gauss-Seidel visits that
// contact first, it stops the disk there, and the second step leaves a pure
// self-stress w m v / dt on both contacts, the disk at rest. Which contact
// comes first is the contact list's order, so the impact is made on each
// side in turn, and the side that leaves the self-stress is kept.
struct Wedge {
  World world;
  double impact_n_per_m;  // m v / dt, N/m
};

Wedge wedge(double warm_start, double towards) {
  const double r = 0.005, v = 0.01;
  WorldDef def = base_def();
  def.solver.warm_start = warm_start;
  DiskDef free = disk(0.1, 0.05, r);
  free.vx = towards * v;
  DiskDef right = disk(0.1 + 2.0 * r, 0.05, r), left = disk(0.1 - 2.0 * r, 0.05, r);
  right.fixed = left.fixed = true;
  def.disks = {free, right, left};
  World world(def);
  const double f = disk_mass(def.density, r) * v / def.step.dt;
  return {std::move(world), f};
}

double normal_force(const World& world, int j) {
  const auto cs = world.contacts();
  const ContactView* c = find_contact(cs, 0, j);
  return c ? c->fn : 0.0;
}

// The side of the impact (+1: towards disk 1, right; -1: disk 2, left) that
// leaves a self-stress under the full warm start.
double self_stressing_side() {
  for (const double towards : {1.0, -1.0}) {
    Wedge w = wedge(1.0, towards);
    w.world.step();
    w.world.step();
    if (normal_force(w.world, 1) > 0.5 * w.impact_n_per_m) return towards;
  }
  return 0.0;
}

}  // namespace

// The gap bias of two contacts touching to round-off leaves ~1e-7 of the
// impact force on them (measured 2.1e-6 N/m of 20.4): the tolerance.
constexpr double kTol = 1e-6;

TEST(WarmStart, FullWarmStartCarriesTheSelfStressOfAWedge) {
  const double side = self_stressing_side();
  ASSERT_NE(side, 0.0) << "neither impact left a self-stress: the test's premise failed";
  Wedge w = wedge(1.0, side);
  const int hit = side > 0 ? 1 : 2, other = 3 - hit;
  w.world.step();
  EXPECT_NEAR(normal_force(w.world, hit), w.impact_n_per_m, kTol * w.impact_n_per_m) << "the impact: m v / dt";
  EXPECT_NEAR(normal_force(w.world, other), 0.0, kTol * w.impact_n_per_m);
  w.world.step();
  const double f = w.impact_n_per_m;
  EXPECT_NEAR(normal_force(w.world, hit), f, kTol * f) << "a self-stress m v / dt on both sides";
  EXPECT_NEAR(normal_force(w.world, other), f, kTol * f);
  // Kept, not decayed; the gap bias adds its ~1e-7 f at every step on top
  // (measured 1.1e-4 N/m in 50 steps): a full warm start sums what each step adds.
  for (int k = 0; k < 50; ++k) w.world.step();
  for (const int j : {hit, other}) {
    EXPECT_GE(normal_force(w.world, j), f * (1.0 - kTol)) << "the full warm start keeps it";
    EXPECT_LE(normal_force(w.world, j), f * (1.0 + 51 * kTol));
  }
  EXPECT_NEAR(w.world.disks()[0].vx, 0.0, 1e-12);
}

TEST(WarmStart, PartialWarmStartLetsTheSelfStressDecayGeometrically) {
  const double side = self_stressing_side();
  ASSERT_NE(side, 0.0) << "neither impact left a self-stress: the test's premise failed";
  for (const double fraction : {0.9, 0.5, 0.0}) {
    SCOPED_TRACE("solver.warm_start = " + std::to_string(fraction));
    Wedge w = wedge(fraction, side);
    const double f = w.impact_n_per_m;
    w.world.step();
    for (int k = 1; k <= 20; ++k) {  // step k + 1 leaves w^k m v / dt on both sides
      w.world.step();
      const double expected = f * std::pow(fraction, k);
      EXPECT_NEAR(normal_force(w.world, 1), expected, kTol * f) << "step " << k + 1;
      EXPECT_NEAR(normal_force(w.world, 2), expected, kTol * f) << "step " << k + 1;
    }
    EXPECT_NEAR(w.world.disks()[0].vx, 0.0, 1e-12) << "the disk stays at rest";
  }
}
TEST(WarmStart, RejectsAFractionOutsideZeroToOne) {
  for (const double bad : {-0.1, 1.5, std::nan("")}) {
    WorldDef def = base_def();
    def.solver.warm_start = bad;
    def.disks.push_back(disk(0.1, 0.05, 0.005));
    EXPECT_THROW(World{def}, InputError) << bad;
  }
}

TEST(WarmStart, SetSolverChecksTheFractionToo) {
  // A `sample.from` case and a YADE engine change the settings of a built world.
  WorldDef def = base_def();
  def.disks.push_back(disk(0.1, 0.05, 0.005));
  World world(def);
  SolverSettings st = world.state().solver;
  st.warm_start = 1.2;
  EXPECT_THROW(world.set_solver(st), InputError);
  EXPECT_EQ(world.state().solver.warm_start, 1.0) << "a rejected setting is not applied";
  st.warm_start = 0.9;
  world.set_solver(st);
  EXPECT_EQ(world.state().solver.warm_start, 0.9);
}
