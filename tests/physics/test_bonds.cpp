// Cemented bonds: tension up to f_a = h l sigma_a, rupture after Omega, and
// the rolling threshold through the tangential-rolling coupling; both
// rupture measures (contact.rupture: displacement, plastic).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "bonds.hpp"
#include "helpers.hpp"

using namespace cemcd;
using namespace cemcd::test;

namespace {

ContactLaw cement(double mu_r) {
  ContactLaw law;
  law.h = 0.1;
  law.sigma_a = 30e3;
  law.mu_s = 0.3;
  law.mu_r = mu_r;
  return law;
}

// Disk 0 fixed at the origin, disk 1 bonded to it at angle 0 (to its right),
// or on top (angle 90 deg), touching.
WorldDef bonded_pair(bool on_top, DiskDef& loaded) {
  WorldDef def = base_def();
  def.bonded_law = cement(0.0167);
  def.unbonded_law = frictional(0.3);
  def.kinetics.creation = BondCreation::Touching;
  const double r = 0.005;
  DiskDef a = disk(0.0, 0.0, r);
  a.fixed = true;
  def.disks.push_back(a);
  loaded = on_top ? disk(0.0, 2 * r, r) : disk(2 * r, 0.0, r);
  return def;
}

}  // namespace

TEST(Bonds, TensionBelowThresholdHolds) {
  DiskDef b;
  WorldDef def = bonded_pair(false, b);
  const double l = 0.01, fa = 0.1 * l * 30e3;  // 30 N/m
  b.fx = 0.8 * fa;                             // pull away from disk 0
  def.disks.push_back(b);
  World world(def);
  for (int k = 0; k < 200; ++k) world.step();
  const auto cs = world.contacts();
  const ContactView* c = find_contact(cs, 0, 1);
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->bonded);
  EXPECT_NEAR(c->fn, -0.8 * fa, 1e-9 * fa);  // tension equal to the pull
  EXPECT_NEAR(world.disks()[1].vx, 0.0, 1e-12);
  EXPECT_NEAR(world.disks()[1].x, 0.01, 1e-12);
}

TEST(Bonds, TensionAboveThresholdOpensAndBreaksAfterOmega) {
  // The same step with either rupture measure: opening at f_a is plastic.
  for (BondRupture mode : {BondRupture::Displacement, BondRupture::Plastic}) {
    SCOPED_TRACE(mode == BondRupture::Plastic ? "plastic" : "displacement");
    DiskDef b;
    WorldDef def = bonded_pair(false, b);
    def.kinetics.rupture = mode;
    const double l = 0.01, fa = 0.1 * l * 30e3, dt = def.step.dt;
    b.fx = 1.5 * fa;
    def.disks.push_back(b);
    World world(def);
    const double m = disk_mass(def.density, 0.005);
    const double a_bonded = (1.5 * fa - fa) / m;
    // Implicit Euler: after k steps x_k = a dt^2 k (k+1) / 2; the bond breaks
    // at the first step where x_k > Omega l.
    const double omega_l = 0.005 * l;
    int k_break = 1;
    while (a_bonded * dt * dt * k_break * (k_break + 1) / 2 <= omega_l) ++k_break;
    for (int k = 1; k < k_break; ++k) {
      world.step();
      const auto cs = world.contacts();
      const ContactView* c = find_contact(cs, 0, 1);
      ASSERT_NE(c, nullptr) << "step " << k;
      ASSERT_TRUE(c->bonded) << "step " << k;
      EXPECT_NEAR(c->fn, -fa, 1e-9 * fa) << "full tension while opening";
      EXPECT_NEAR(world.disks()[1].vx, k * dt * a_bonded, 1e-12);
    }
    const StepReport rep = world.step();
    EXPECT_EQ(rep.bonds_broken, 1) << "breaks at step " << k_break;
    EXPECT_EQ(world.state().counters.bonds_broken, 1);
    // Broken for good: no tension any more, free flight at F/m.
    const double v0 = world.disks()[1].vx;
    world.step();
    EXPECT_NEAR(world.disks()[1].vx - v0, dt * 1.5 * fa / m, 1e-12);
    for (const ContactView& c : world.contacts()) EXPECT_FALSE(c.bonded);
  }
}

TEST(Bonds, RollingThresholdThroughTangentialCoupling) {
  // Disk 1 bonded on top of fixed disk 0, pushed horizontally at its centre:
  // the tangential force F at the contact (lever r) is balanced by the
  // rolling couple |M| = r F, which holds while r F < mu_r l f_a (sliding
  // would need F > mu_s f_a, far higher).
  const double r = 0.005, l = 0.01, fa = 0.1 * l * 30e3, mu_r = 0.0167;
  const double F_roll = mu_r * l * fa / r;
  for (double frac : {0.5, 0.95}) {
    DiskDef b;
    WorldDef def = bonded_pair(true, b);
    b.fx = frac * F_roll;
    def.disks.push_back(b);
    World world(def);
    for (int k = 0; k < 100; ++k) world.step();
    const auto cs = world.contacts();
    const ContactView* c = find_contact(cs, 0, 1);
    ASSERT_NE(c, nullptr);
    EXPECT_TRUE(c->bonded);
    // n = (0, 1), t = (-1, 0): the contact pushes disk 1 back with ft t = -F x.
    EXPECT_NEAR(c->ft, frac * F_roll, 1e-9 * F_roll);
    EXPECT_NEAR(c->m, -r * frac * F_roll, 1e-9 * r * F_roll);
    EXPECT_NEAR(c->fn, 0.0, 1e-9 * F_roll);
    EXPECT_NEAR(world.disks()[1].vx, 0.0, 1e-12);
    EXPECT_NEAR(world.disks()[1].w, 0.0, 1e-10);
  }
  int broke_at_by_mode[2] = {-1, -1};
  for (BondRupture mode : {BondRupture::Displacement, BondRupture::Plastic}) {
    SCOPED_TRACE(mode == BondRupture::Plastic ? "plastic" : "displacement");
    DiskDef b;
    WorldDef def = bonded_pair(true, b);
    def.kinetics.rupture = mode;
    b.fx = 1.2 * F_roll;
    def.disks.push_back(b);
    World world(def);
    world.step();
    {
      const auto cs = world.contacts();
      const ContactView* c = find_contact(cs, 0, 1);
      ASSERT_NE(c, nullptr);
      EXPECT_TRUE(c->bonded);
      EXPECT_NEAR(std::abs(c->m), mu_r * l * (c->fn + fa), 1e-9 * r * F_roll) << "at the rolling bound";
      EXPECT_LT(world.disks()[1].w, 0.0) << "rolls clockwise over disk 0";
    }
    int broke_at = -1;
    for (int k = 2; k < 20000 && broke_at < 0; ++k) {
      if (world.step().bonds_broken > 0) broke_at = k;
    }
    EXPECT_GT(broke_at, 0) << "rolling moves the bonded point out of Omega";
    broke_at_by_mode[mode == BondRupture::Plastic] = broke_at;
  }
  // Rolling at its bound is plastic: the same step with either measure.
  EXPECT_EQ(broke_at_by_mode[0], broke_at_by_mode[1]);
}

TEST(Bonds, PlasticRuptureZoneFollowsAStickingBondsCreep) {
  // Three bonded disks (a rigid triangle) pushed off their centre of mass:
  // the cluster spins up, the forces its bonds carry (far below their
  // thresholds) turn every step, and the NLGS at a loose tol leaves a
  // residual each step, so the bonded points creep. With contact.rupture =
  // plastic (no tangential or rolling creep steered back) the rupture zone
  // moves with the point while the bond sticks: the distance that counts
  // towards Omega stays at round-off while the point itself has crept
  // (with the displacement measure it all counts: 5.5e-8 m here, ~1e-3 Omega l).
  WorldDef def = base_def();
  def.bonded_law = cement(0.0167);
  def.kinetics.creation = BondCreation::Touching;
  def.kinetics.rupture = BondRupture::Plastic;
  def.solver.tol = 1e-3;
  def.solver.tol_max = 1e-2;
  const double r = 0.005;
  const double xs[3] = {0.0, 2 * r, r}, ys[3] = {0.0, 0.0, r * std::sqrt(3.0)};
  for (int k = 0; k < 3; ++k) {
    DiskDef d = disk(xs[k], ys[k], r);
    if (k == 0) d.fx = 0.2;  // N/m
    def.disks.push_back(d);
  }
  World world(def);
  for (int k = 0; k < 4000; ++k) ASSERT_EQ(world.step().bonds_broken, 0);
  ASSERT_GT(std::abs(world.disks()[0].w), 1.0) << "the cluster spins (rad/s)";
  WorldState geometric = world.state();
  geometric.kinetics.rupture = BondRupture::Displacement;
  ASSERT_EQ(world.state().contacts.size(), 3u);
  double crept = 0.0, counted = 0.0;
  for (const Contact& c : world.state().contacts) {
    ASSERT_TRUE(c.bonded);
    crept = std::max(crept, detail::bond_displacement(geometric, c));
    counted = std::max(counted, detail::bond_displacement(world.state(), c));
  }
  std::printf("crept %.3g m, counted towards Omega %.3g m\n", crept, counted);
  // The anchor points are single precision: ~5e-10 m at r = 5e-3 m, so a
  // freshly anchored bond already reads up to ~3e-10 m.
  EXPECT_GT(crept, 1e-8) << "the points crept (m)";
  EXPECT_LT(counted, 1e-9) << "none of it counts towards Omega (m)";
}
