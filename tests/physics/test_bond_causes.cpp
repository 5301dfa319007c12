// Bond ruptures by cause (cemcd::BreakCause, detail::rupture_cause): a bond
// pulled apart breaks in tension, one pushed along its tangent while its
// rolling resistance holds breaks sliding, one rolled over its neighbour
// breaks rolling, one pushed past both bounds breaks in a mix, and one
// between two driven sides breaks stuck (below every threshold); each
// rupture is listed once, at its contact point, in WorldState::last_breaks.
#include <gtest/gtest.h>

#include <cmath>

#include "bonds.hpp"
#include "helpers.hpp"

using namespace cemcd;
using namespace cemcd::test;

namespace {

constexpr double kR = 0.005, kL = 0.01;
constexpr double kFa = 0.1 * kL * 30e3;  // f_a = h l sigma_a = 30 N/m

ContactLaw cement(double mu_r) {
  ContactLaw law;
  law.h = 0.1;
  law.sigma_a = 30e3;
  law.mu_s = 0.3;
  law.mu_r = mu_r;
  return law;
}

// Disk 0 fixed at the origin, disk 1 bonded to it on its right or on top.
WorldDef bonded_pair(double mu_r, bool on_top, double fx, double fy) {
  WorldDef def = base_def();
  def.bonded_law = cement(mu_r);
  def.kinetics.creation = BondCreation::Touching;
  DiskDef a = disk(0.0, 0.0, kR);
  a.fixed = true;
  def.disks.push_back(a);
  DiskDef b = on_top ? disk(0.0, 2 * kR, kR) : disk(2 * kR, 0.0, kR);
  b.fx = fx;
  b.fy = fy;
  def.disks.push_back(b);
  return def;
}

// Steps until the first rupture (at most max_steps); its record, and the step.
struct FirstBreak {
  bool found = false;
  int step = 0;
  BondBreak record;
};
FirstBreak run_to_first_break(World& world, int max_steps) {
  FirstBreak f;
  for (int k = 1; k <= max_steps; ++k) {
    const StepReport rep = world.step();
    EXPECT_EQ(static_cast<int>(world.state().last_breaks.size()), rep.bonds_broken) << "step " << k;
    if (rep.bonds_broken > 0) {
      f.found = true;
      f.step = k;
      f.record = world.state().last_breaks.front();
      return f;
    }
  }
  return f;
}

}  // namespace

TEST(BondCauses, PulledApartBreaksInTensionAtItsContactPoint) {
  World world(bonded_pair(0.0167, false, 1.5 * kFa, 0.0));
  const FirstBreak b = run_to_first_break(world, 1000);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.record.cause, BreakCause::Tension);
  // The contact point is the middle of the gap on the line of centres: the
  // gap is just over Omega l = 5e-5 m when the bond goes.
  const double x1 = world.disks()[1].x, gap = x1 - 2 * kR;
  EXPECT_GT(gap, 0.005 * kL);
  EXPECT_NEAR(b.record.x, kR + 0.5 * gap, 1e-12);
  EXPECT_NEAR(b.record.y, 0.0, 1e-12);
  EXPECT_NEAR(b.record.nx, 1.0, 1e-7);
  EXPECT_NEAR(b.record.ny, 0.0, 1e-7);
  // The next step breaks nothing and lists nothing.
  EXPECT_EQ(world.step().bonds_broken, 0);
  EXPECT_TRUE(world.state().last_breaks.empty());
}

TEST(BondCauses, PushedAlongItsTangentWithRollingHeldBreaksSliding) {
  // On top of disk 0, pushed horizontally at its centre with 0.5 f_a (above
  // mu_s f_a = 0.3 f_a): the tangential force sits at the Coulomb bound. The
  // couple that keeps the disk from rolling, r mu_s f_a = 1.5e-3 f_a m, is
  // within mu_r l f_a = 1e-2 f_a m for mu_r = 1: the bond slides, not rolls.
  World world(bonded_pair(1.0, true, 0.5 * kFa, 0.0));
  const FirstBreak b = run_to_first_break(world, 20000);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.record.cause, BreakCause::Sliding);
  EXPECT_NEAR(b.record.ny, 1.0, 1e-3);  // normal from disk 0 up to disk 1
  EXPECT_NEAR(world.disks()[1].w, 0.0, 1e-9) << "it did not roll";
}

TEST(BondCauses, RolledOverItsNeighbourBreaksRolling) {
  // On top, pushed with 1.2 times the force whose couple r F reaches the
  // rolling bound mu_r l f_a (0.0334 f_a, far below the sliding bound).
  const double mu_r = 0.0167, f_roll = mu_r * kL * kFa / kR;
  World world(bonded_pair(mu_r, true, 1.2 * f_roll, 0.0));
  const FirstBreak b = run_to_first_break(world, 20000);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.record.cause, BreakCause::Rolling);
  EXPECT_LT(world.disks()[1].w, 0.0) << "it rolled clockwise over disk 0";
}

TEST(BondCauses, PushedPastBothBoundsBreaksInAMix) {
  // Pushed with 2 f_a: above the sliding bound and, through the couple, the
  // rolling one; both sit at their thresholds.
  World world(bonded_pair(0.0167, true, 2.0 * kFa, 0.0));
  const FirstBreak b = run_to_first_break(world, 20000);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.record.cause, BreakCause::Mixed);
}

TEST(BondCauses, WithoutRollingResistanceABondBelowTheOtherBoundsRolls) {
  // mu_r = 0 (the construction law): rolling is free, so the push that
  // rolls the disk breaks the bond "rolling" though no rolling bound exists.
  World world(bonded_pair(0.0, true, 0.05 * kFa, 0.0));
  const FirstBreak b = run_to_first_break(world, 20000);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.record.cause, BreakCause::Rolling);
}

TEST(BondCauses, ABondBetweenTwoDrivenSidesBreaksStuck) {
  // Two disks stacked between the walls, each bonded to its wall and to the
  // other, each attached to its wall; the held top wall is driven sideways.
  // Their bond is outside the solve (nothing in it can move): it is carried
  // out of Omega kinematically, below every threshold.
  WorldDef def = base_def();
  def.bonded_law = cement(0.0167);
  def.kinetics.creation = BondCreation::Touching;
  def.periodic_width = 0.1;
  def.bottom_wall = 0.0;
  def.top_wall = 4 * kR;
  def.disks.push_back(disk(0.05, kR, kR));
  def.disks.push_back(disk(0.05, 3 * kR, kR));
  World world(def);
  ASSERT_EQ(world.attach_disks_touching_walls(), 2);
  world.hold_top_wall();
  world.set_top_wall_velocity_x(1e-3);
  const FirstBreak b = run_to_first_break(world, 2000);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.record.cause, BreakCause::Stuck);
  EXPECT_NEAR(b.record.y, 2 * kR, 1e-9) << "the disk-disk bond, between the two";
  // Omega l = 5e-5 m of relative slide at 1e-7 m a step: about 500 steps.
  EXPECT_NEAR(b.step, 500, 5);
}

TEST(BondCauses, PlasticRuptureCountsTheSameTensionBreakAtTheSameStep) {
  // Opening at f_a is plastic: both rupture measures break it at one step, in tension.
  int step[2] = {0, 0};
  for (BondRupture mode : {BondRupture::Displacement, BondRupture::Plastic}) {
    WorldDef def = bonded_pair(0.0167, false, 1.5 * kFa, 0.0);
    def.kinetics.rupture = mode;
    World world(def);
    const FirstBreak b = run_to_first_break(world, 1000);
    ASSERT_TRUE(b.found);
    EXPECT_EQ(b.record.cause, BreakCause::Tension);
    step[mode == BondRupture::Plastic] = b.step;
  }
  EXPECT_EQ(step[0], step[1]);
}
