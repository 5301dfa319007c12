// Exact static forces: a stack at rest under gravity, and the stress tensor
// of a column squeezed by a stress-controlled wall.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "helpers.hpp"

using namespace cemcd;
using namespace cemcd::test;

TEST(Static, StackUnderGravityCarriesTheWeightAbove) {
  // Plain NLGS, with its drift followed (solver.extrapolate), and split in
  // two parts (solver.threads = 2: disks 0 and 1 in part 0 with the bottom
  // wall, disk 2 in part 1, contact 1-2 a separator): the moves and the
  // order only change the path to the fixed point. So does a partial warm
  // start (solver.warm_start < 1: test_warm_start.cpp): the forces the load
  // needs are the same whatever the NLGS starts from.
  struct Setting {
    double follow;
    int threads;
    double warm_start;
  };
  for (const auto &[follow, threads, warm_start] :
       {Setting{0.0, 1, 1.0}, Setting{200.0, 1, 1.0}, Setting{0.0, 2, 1.0},
        Setting{200.0, 2, 1.0}, Setting{0.0, 1, 0.9}, Setting{0.0, 1, 0.5},
        Setting{0.0, 1, 0.0}}) {
    SCOPED_TRACE("solver.extrapolate = " + std::to_string(follow) +
                 ", threads = " + std::to_string(threads) +
                 ", warm_start = " + std::to_string(warm_start));
    WorldDef def = base_def();
    def.solver.extrapolate = follow;
    def.solver.threads = threads;
    def.solver.warm_start = warm_start;
    def.gravity = {0.0, -9.81};
    def.bottom_wall = 0.0;
    const double r[3] = {0.006, 0.004, 0.005};
    double y = 0.0;
    for (double ri : r) {
      def.disks.push_back(disk(0.1, y + ri, ri));
      y += 2.0 * ri;
    }
    World world(def);
    int moves = 0;
    for (int k = 0; k < 20; ++k)
      moves += world.step().drift_moves;
    if (follow > 0.0) {
      EXPECT_GT(moves, 0) << "the drift path was not exercised";
    }
    const double g = 9.81, rho = def.density;
    const double m0 = disk_mass(rho, r[0]), m1 = disk_mass(rho, r[1]),
                 m2 = disk_mass(rho, r[2]);
    const auto cs = world.contacts();
    const ContactView *wall = find_contact(cs, 0, kBottomWall);
    const ContactView *c01 = find_contact(cs, 0, 1);
    const ContactView *c12 = find_contact(cs, 1, 2);
    ASSERT_TRUE(wall && c01 && c12);
    EXPECT_NEAR(wall->fn, (m0 + m1 + m2) * g, 1e-9 * (m0 + m1 + m2) * g);
    EXPECT_NEAR(c01->fn, (m1 + m2) * g, 1e-9 * (m1 + m2) * g);
    EXPECT_NEAR(c12->fn, m2 * g, 1e-9 * m2 * g);
    EXPECT_NEAR(wall->ft, 0.0, 1e-12);
    for (const DiskView &d : world.disks()) {
      EXPECT_NEAR(d.vx, 0.0, 1e-12);
      EXPECT_NEAR(d.vy, 0.0, 1e-12);
    }
    // The disks stay where they were (no sinking, no drift).
    EXPECT_NEAR(world.disks()[2].y, 2 * r[0] + 2 * r[1] + r[2], 1e-12);
  }
}

TEST(Static, StressOfAColumnEqualsTheWallLoad) {
  // A column of disks between a fixed bottom wall and a stress-controlled top
  // wall, periodic in x, no gravity: at equilibrium sigma_yy = sigma_wall,
  // sigma_xx = sigma_xy = 0 (Eqs. 12-13 with V = width x height). One
  // thread, and two parts (disks 0-1 with the bottom wall, disks 2-3 with the
  // top wall, contact 1-2 between them).
  for (const int threads : {1, 2}) {
    SCOPED_TRACE("solver.threads = " + std::to_string(threads));
    WorldDef def = base_def();
    def.solver.threads = threads;
    def.periodic_width = 0.05;
    def.bottom_wall = 0.0;
    const double r[4] = {0.005, 0.004, 0.006, 0.005};
    double y = 0.0;
    for (double ri : r) {
      def.disks.push_back(disk(0.02, y + ri, ri));
      y += 2.0 * ri;
    }
    def.top_wall = y + 1e-4; // a small gap: the wall comes down onto the column
    World world(def);
    const double sigma = 1500.0; // Pa
    world.set_top_wall_stress(sigma);
    for (int k = 0; k < 400; ++k)
      world.step();
    const auto vol = sample_volume(world);
    ASSERT_TRUE(vol.has_value());
    EXPECT_NEAR(*vol, 0.05 * y,
                1e-9 * 0.05 * y); // the wall rests on the column
    const Stress2 st = stress_tensor(world, *vol);
    EXPECT_NEAR(st.yy, sigma, 1e-6 * sigma);
    EXPECT_NEAR(st.xx, 0.0, 1e-9 * sigma);
    EXPECT_NEAR(st.xy, 0.0, 1e-9 * sigma);
    EXPECT_NEAR(world.top_wall_force_y(), sigma * 0.05, 1e-6 * sigma * 0.05);
    const Principal p = principal(st);
    const double scale = 3000.0;
    EXPECT_NEAR(p_star(p, scale), sigma / 2 / scale, 1e-6);
    EXPECT_NEAR(q_star(p, scale), sigma / 2 / scale, 1e-6);
    // A slab holding the two lower disks: same vertical stress.
    const Slab lower{0.0, 2 * r[0] + 2 * r[1]};
    const Stress2 sl =
        stress_tensor(world, 0.05 * (lower.y_hi - lower.y_lo), lower);
    EXPECT_NEAR(sl.yy, sigma, 1e-6 * sigma);
  }
}
