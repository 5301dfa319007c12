// The wall measurements of cemcd/measure.hpp that a series row and the YADE
// plugin's observe() share: strains from the walls (paper Eq. 15), the
// sample height, the imposed stress and the inertia number.
#include <gtest/gtest.h>

#include <cmath>

#include "cemcd/measure.hpp"
#include "cemcd/world.hpp"

using namespace cemcd;

namespace {
// A free disk of radius 0.05 m at (0.5, 0.1) m, touching none of the tests' walls (y = 0, 0.4, 0.5).
DiskDef one_disk() {
  DiskDef disk;
  disk.x = 0.5;
  disk.y = 0.1;
  disk.r = 0.05;
  return disk;
}
}  // namespace

TEST(Measure, WallStrainOfASimpleShearIsPureDistortion) {
  // Height unchanged, wall moved by half the height: gamma = 0.5, no volume
  // change, eps_1 - eps_3 = 2 sqrt(0 + (gamma / 2)^2) = gamma.
  const WallStrain e = wall_strain(2.0, 2.0, 1.0);
  EXPECT_DOUBLE_EQ(e.gamma, 0.5);
  EXPECT_DOUBLE_EQ(e.eps_yy, 0.0);
  EXPECT_NEAR(e.eps_p, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(e.eps_q, 0.5);
}

TEST(Measure, WallStrainOfAnOedometricCompression) {
  // 10 % shorter, no shear: eps_yy = 0.1 (compression positive), eps_xx = 0,
  // so eps_1 = 0.1, eps_3 = 0: eps_p = eps_q = 0.1.
  const WallStrain e = wall_strain(0.9, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(e.gamma, 0.0);
  EXPECT_NEAR(e.eps_yy, 0.1, 1e-15);
  EXPECT_NEAR(e.eps_p, 0.1, 1e-15);
  EXPECT_NEAR(e.eps_q, 0.1, 1e-15);
  // Dilation with shear: y 1.2 of y0 = 1, x = 0.6: gamma = 0.5, eps_yy = -0.2;
  // eps_1,3 = -0.1 +- sqrt(0.01 + 0.0625).
  const WallStrain d = wall_strain(1.2, 1.0, 0.6);
  EXPECT_DOUBLE_EQ(d.gamma, 0.5);
  EXPECT_NEAR(d.eps_p, -0.2, 1e-15);
  EXPECT_NEAR(d.eps_q, 2.0 * std::sqrt(0.0725), 1e-15);
}

TEST(Measure, InertiaNumberAndWhereItIsUndefined) {
  // I = v / H * d / sqrt(sigma / rho), |v| and |sigma|.
  const double expected = 0.02 / 0.5 * 0.01 / std::sqrt(130.0 / 2600.0);
  EXPECT_DOUBLE_EQ(*inertia_number(0.02, 0.5, 0.01, 130.0, 2600.0), expected);
  EXPECT_DOUBLE_EQ(*inertia_number(-0.02, 0.5, 0.01, -130.0, 2600.0), expected);
  EXPECT_FALSE(inertia_number(0.02, 0.5, 0.01, 0.0, 2600.0));
  EXPECT_FALSE(inertia_number(0.02, 0.0, 0.01, 130.0, 2600.0));
  EXPECT_FALSE(inertia_number(0.02, 0.5, 0.01, 130.0, 0.0));
}

TEST(Measure, SampleHeightAndWallStressNeedTheirWalls) {
  WorldDef def;
  def.periodic_width = 1.0;
  def.disks.push_back(one_disk());
  EXPECT_FALSE(sample_height(World(def)));
  def.bottom_wall = 0.0;
  EXPECT_FALSE(sample_height(World(def)));  // no top wall
  def.top_wall = 0.4;
  World w(def);
  ASSERT_TRUE(sample_height(w));
  EXPECT_DOUBLE_EQ(*sample_height(w), 0.4);
  EXPECT_FALSE(wall_sigma(w));  // held, not stress-controlled
  w.set_top_wall_stress(250.0);
  ASSERT_TRUE(wall_sigma(w));
  EXPECT_DOUBLE_EQ(*wall_sigma(w), 250.0);
}

TEST(Measure, SampleStressNeedsAVolumeAndPStarAScale) {
  WorldDef def;
  def.disks.push_back(one_disk());
  def.bottom_wall = 0.0;
  def.top_wall = 0.4;
  EXPECT_FALSE(sample_stress(World(def), 1.0));  // not periodic: no sample volume
  def.periodic_width = 1.0;
  const World w(def);
  const std::optional<SampleStress> none = sample_stress(w, 0.0);
  ASSERT_TRUE(none);
  // e = V / V_p - 1 with V = 1 m x 0.4 m and one disk of radius 0.05 m.
  EXPECT_DOUBLE_EQ(none->void_ratio, 0.4 / (M_PI * 0.05 * 0.05) - 1.0);
  EXPECT_FALSE(none->p_star);
  EXPECT_FALSE(none->q_star);
  const std::optional<SampleStress> scaled = sample_stress(w, 10.0);
  ASSERT_TRUE(scaled && scaled->p_star && scaled->q_star);
  EXPECT_EQ(*scaled->p_star, 0.0);  // no contact carries a force
  EXPECT_EQ(scaled->sigma.yy, 0.0);
}

TEST(Measure, TopWallReadingGivesItsStrainsOnlyWithAReference) {
  WorldDef def;
  def.periodic_width = 1.0;
  def.bottom_wall = 0.0;
  def.top_wall = 0.5;
  def.disks.push_back(one_disk());
  World w(def);
  const double x_shift0 = -0.25;  // the wall stands 0.25 m right of its reference
  EXPECT_FALSE(read_top_wall(World(WorldDef{}), 0.0, 0.5, 1.0, 0.01));  // no top wall

  // Held wall, no strain reference: displacement and velocity only.
  w.set_top_wall_velocity_x(0.02);
  const std::optional<TopWallReading> held = read_top_wall(w, x_shift0, std::nullopt, 10.0, 0.01);
  ASSERT_TRUE(held);
  EXPECT_DOUBLE_EQ(held->x_wall_m, 0.25);
  EXPECT_DOUBLE_EQ(held->v_wall_m_s, 0.02);
  EXPECT_FALSE(held->sigma_star);
  EXPECT_FALSE(held->inertia_number);
  EXPECT_FALSE(held->y_wall_m);
  EXPECT_FALSE(held->strain);

  // Stress-controlled, with a reference height 0.5 m: gamma = 0.25 / 0.5,
  // sigma* = 130 / 10, I over the whole height (0.5 m).
  w.set_top_wall_stress(130.0);
  const std::optional<TopWallReading> r = read_top_wall(w, x_shift0, 0.5, 10.0, 0.01);
  ASSERT_TRUE(r && r->sigma_star && r->inertia_number && r->y_wall_m && r->strain);
  EXPECT_DOUBLE_EQ(*r->sigma_star, 13.0);
  EXPECT_DOUBLE_EQ(*r->inertia_number, 0.02 / 0.5 * 0.01 / std::sqrt(130.0 / 2600.0));
  EXPECT_DOUBLE_EQ(*r->y_wall_m, 0.5);
  EXPECT_DOUBLE_EQ(r->strain->gamma, 0.5);
  EXPECT_NEAR(r->strain->eps_p, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(r->strain->eps_q, 0.5);
  EXPECT_FALSE(read_top_wall(w, x_shift0, 0.5, 0.0, 0.01)->sigma_star);  // no stress scale
}
