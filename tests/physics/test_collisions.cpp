// Momentum: perfectly inelastic collisions (restitution 0), and contacts
// across the periodic boundary.
#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace cemcd;
using namespace cemcd::test;

TEST(Collision, HeadOnIsPerfectlyInelasticAndConservesMomentum) {
  WorldDef def = base_def();
  DiskDef a = disk(0.0, 0.0, 0.006);
  a.vx = 0.3;
  DiskDef b = disk(0.0125, 0.0, 0.004);
  b.vx = -0.1;
  def.disks = {a, b};
  World world(def);
  const double ma = disk_mass(def.density, a.r), mb = disk_mass(def.density, b.r);
  const double p0 = ma * a.vx + mb * b.vx;
  for (int k = 0; k < 40; ++k) world.step();  // gap 0.0025 m closes at 0.4 m/s in ~63 dt
  for (int k = 0; k < 40; ++k) world.step();
  const auto d = world.disks();
  EXPECT_NEAR(ma * d[0].vx + mb * d[1].vx, p0, 1e-15);
  EXPECT_NEAR(d[0].vx, d[1].vx, 1e-12) << "no rebound";
  EXPECT_NEAR(d[0].vx, p0 / (ma + mb), 1e-12);
  EXPECT_NEAR(d[1].x - d[0].x, a.r + b.r, 1e-12) << "they touch, no overlap";
}

TEST(Collision, ObliqueWithFrictionConservesMomentum) {
  // Two disks touching (gap 0) along an oblique normal, approaching and
  // sliding on each other: the impulses act at the common contact point, so
  // linear and angular momentum (about the origin) are both conserved. (With
  // a positive gap, the predicted-gap law lets a frictional impulse act
  // across the gap, which changes L by gap * P_t; hence gap 0 here.)
  WorldDef def = base_def();
  const double r = 0.005, ang = 0.4;
  DiskDef a = disk(0.0, 0.0, r);
  a.vx = 0.2;
  a.w = 30.0;
  DiskDef b = disk(2 * r * std::cos(ang), 2 * r * std::sin(ang), r);
  b.vx = -0.1;
  b.vy = 0.02;
  def.disks = {a, b};
  World world(def);
  const double m = disk_mass(def.density, r), I = 0.5 * m * r * r;
  auto momenta = [&](const std::vector<DiskView>& d, double& px, double& py, double& L) {
    px = py = L = 0.0;
    for (const DiskView& v : d) {
      px += m * v.vx;
      py += m * v.vy;
      L += m * (v.x * v.vy - v.y * v.vx) + I * v.w;
    }
  };
  double px0, py0, L0;
  momenta(world.disks(), px0, py0, L0);
  world.step();
  ASSERT_FALSE(world.contacts().empty());
  EXPECT_GT(world.contacts()[0].fn, 0.0);
  EXPECT_GT(std::abs(world.contacts()[0].ft), 0.0) << "friction acts";
  double px, py, L;
  momenta(world.disks(), px, py, L);
  EXPECT_NEAR(px, px0, 1e-14 * std::abs(px0));
  EXPECT_NEAR(py, py0, 1e-14 * std::abs(py0));
  EXPECT_NEAR(L, L0, 1e-12 * std::abs(L0));
  // Over many steps (contact lost, free flight) linear momentum stays exact.
  for (int k = 0; k < 500; ++k) world.step();
  momenta(world.disks(), px, py, L);
  EXPECT_NEAR(px, px0, 1e-14 * std::abs(px0));
  EXPECT_NEAR(py, py0, 1e-14 * std::abs(py0));
}

TEST(Periodic, ContactAcrossTheBoundaryTransmitsForce) {
  // Two disks touching across x = 0 of a periodic cell 0.1 m wide, pushed
  // towards each other through the boundary by opposite forces.
  WorldDef def = base_def();
  def.periodic_width = 0.1;
  const double r = 0.005;
  DiskDef a = disk(0.002, 0.0, r);        // its left side crosses x = 0
  DiskDef b = disk(0.1 - 0.008, 0.0, r);  // just left of the boundary: gap 0
  a.fx = -2.0;                            // pushes a to the left, onto b's image
  b.fx = 2.0;
  def.disks = {a, b};
  World world(def);
  for (int k = 0; k < 20; ++k) world.step();
  const auto cs = world.contacts();
  const ContactView* c = find_contact(cs, 0, 1);
  ASSERT_NE(c, nullptr) << "the pair is found through the periodic image";
  EXPECT_NEAR(c->fn, 2.0, 1e-9);
  EXPECT_NEAR(std::abs(c->n.x), 1.0, 1e-12);
  const auto d = world.disks();
  EXPECT_NEAR(d[0].vx, 0.0, 1e-12);
  EXPECT_NEAR(d[1].vx, 0.0, 1e-12);
  EXPECT_NEAR(d[0].x, 0.002, 1e-12);
}

TEST(Periodic, DiskCrossingTheBoundaryWrapsAndCollides) {
  WorldDef def = base_def();
  def.periodic_width = 0.1;
  DiskDef a = disk(0.09, 0.0, 0.005);
  a.vx = 0.5;
  DiskDef b = disk(0.02, 0.0, 0.005);
  def.disks = {a, b};
  World world(def);
  const double m = disk_mass(def.density, 0.005);
  for (int k = 0; k < 1000; ++k) world.step();
  const auto d = world.disks();
  EXPECT_NEAR(m * (d[0].vx + d[1].vx), m * 0.5, 1e-15);
  EXPECT_NEAR(d[0].vx, 0.25, 1e-12) << "inelastic: both move at half the speed";
  EXPECT_GE(d[0].x, 0.0);
  EXPECT_LT(d[0].x, 0.1);
}
