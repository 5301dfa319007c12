// A disk pushed at its centre along a wall (I = m r^2 / 2): it rolls without
// slipping while F < 3 mu_s m g, and slips above (exact velocities).
#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace cemcd;
using namespace cemcd::test;

namespace {

struct Pushed {
  double vx, w;
};

Pushed push(double force_over_mug, int steps) {
  WorldDef def = base_def();
  const double r = 0.005, mu = 0.3, g = 9.81;
  def.gravity = {0.0, -g};
  def.bottom_wall = 0.0;
  def.bonded_law = frictional(mu);
  def.unbonded_law = frictional(mu);
  DiskDef d = disk(0.0, r, r);
  const double m = disk_mass(def.density, r);
  d.fx = force_over_mug * mu * m * g;
  def.disks.push_back(d);
  World world(def);
  for (int k = 0; k < steps; ++k) world.step();
  const DiskView v = world.disks()[0];
  return {v.vx, v.w};
}

}  // namespace

TEST(Friction, RollsWithoutSlipBelowThreeMuMg) {
  const double r = 0.005, mu = 0.3, g = 9.81, dt = 1e-4;
  const int n = 50;
  for (double f : {0.5, 2.0, 2.9}) {
    const Pushed p = push(f, n);
    const double F_over_m = f * mu * g;
    const double a = 2.0 * F_over_m / 3.0;  // a = F / (m + I/r^2)
    EXPECT_NEAR(p.vx, n * dt * a, 1e-10) << "F = " << f << " mu m g";
    EXPECT_NEAR(p.w, -p.vx / r, 1e-8) << "no slip: v = -w r";
  }
}

TEST(Friction, SlipsAboveThreeMuMg) {
  const double r = 0.005, mu = 0.3, g = 9.81, dt = 1e-4;
  const int n = 50;
  for (double f : {3.1, 5.0}) {
    const Pushed p = push(f, n);
    const double a = (f - 1.0) * mu * g;        // (F - mu m g) / m
    const double alpha = -2.0 * mu * g / r;     // -mu m g r / I
    EXPECT_NEAR(p.vx, n * dt * a, 1e-10) << "F = " << f << " mu m g";
    EXPECT_NEAR(p.w, n * dt * alpha, 1e-8);
    EXPECT_GT(p.vx + p.w * r, 1e-6) << "the contact point slides";
  }
}
