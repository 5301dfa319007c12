// The contact fabric (cemcd::contact_fabric) of packings whose orientations
// are known, and the yield point as the first rigid peak of q*
// (cemcd::find_yield) on histories whose peaks are known.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "cemcd/analysis.hpp"
#include "helpers.hpp"

using namespace cemcd;
using namespace cemcd::test;

namespace {

constexpr double kR = 0.005;

World packing(const std::vector<std::pair<double, double>>& centres, BondCreation bonds) {
  WorldDef def = base_def();
  def.kinetics.creation = bonds;
  for (auto [x, y] : centres) def.disks.push_back(disk(x, y, kR));
  return World(def);
}

int total(const FabricPart& f) { return std::accumulate(f.counts.begin(), f.counts.end(), 0); }

}  // namespace

TEST(Fabric, ASquareLatticeIsIsotropicInTheSecondOrder) {
  // 3 x 3 touching disks: 6 horizontal and 6 vertical contacts.
  std::vector<std::pair<double, double>> c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.push_back({2 * kR * i, 2 * kR * j});
  const Fabric f = contact_fabric(packing(c, BondCreation::Touching), 18);
  ASSERT_EQ(f.sectors, 18);
  EXPECT_EQ(f.all.n, 12);
  EXPECT_EQ(f.all.counts[0], 6);  // [0, 10) degrees
  EXPECT_EQ(f.all.counts[9], 6);  // [90, 100) degrees
  EXPECT_EQ(total(f.all), 12);
  EXPECT_NEAR(f.all.anisotropy, 0.0, 1e-12);
  EXPECT_EQ(f.bonded.n, 12) << "all touching: bonded";
  EXPECT_EQ(f.unbonded.n, 0);
  EXPECT_EQ(f.unbonded.anisotropy, 0.0);
}

TEST(Fabric, AChainHasAnisotropyTwoAlongItself) {
  // Four disks in a row at 30 degrees: three contacts of one orientation.
  const double a = M_PI / 6;
  std::vector<std::pair<double, double>> c;
  for (int k = 0; k < 4; ++k) c.push_back({2 * kR * k * std::cos(a), 2 * kR * k * std::sin(a)});
  const Fabric f = contact_fabric(packing(c, BondCreation::Never), 18);
  EXPECT_EQ(f.unbonded.n, 3);
  EXPECT_EQ(f.bonded.n, 0);
  EXPECT_EQ(f.unbonded.counts[3], 3);  // [30, 40) degrees
  EXPECT_NEAR(f.unbonded.anisotropy, 2.0, 1e-9);
  EXPECT_NEAR(f.unbonded.direction_deg, 30.0, 1e-6);
}

TEST(Fabric, OrientationsFoldIntoHalfATurn) {
  // A chain at 150 degrees (= -30): the normals point one way or the other
  // along it, the orientation is the same, folded into [0, 180).
  const double a = 5 * M_PI / 6;
  std::vector<std::pair<double, double>> c;
  for (int k = 0; k < 3; ++k) c.push_back({2 * kR * k * std::cos(a), 2 * kR * k * std::sin(a)});
  const Fabric f = contact_fabric(packing(c, BondCreation::Never), 6);
  EXPECT_EQ(f.all.counts[5], 2);  // [150, 180)
  EXPECT_NEAR(f.all.direction_deg, 150.0, 1e-6);
}

TEST(Fabric, AHexagonalPatchIsIsotropicInTheSecondOrder) {
  // Seven disks: a centre and its six neighbours, turned by 15 degrees (off
  // the sector edges): 12 contacts, 4 each at 15, 75 and 135 degrees.
  std::vector<std::pair<double, double>> c{{0.0, 0.0}};
  for (int k = 0; k < 6; ++k) {
    const double a = M_PI / 12 + k * M_PI / 3;
    c.push_back({2 * kR * std::cos(a), 2 * kR * std::sin(a)});
  }
  const Fabric f = contact_fabric(packing(c, BondCreation::Touching), 3);
  EXPECT_EQ(f.all.n, 12);
  EXPECT_EQ(f.all.counts[0], 4);
  EXPECT_EQ(f.all.counts[1], 4);
  EXPECT_EQ(f.all.counts[2], 4);
  EXPECT_NEAR(f.all.anisotropy, 0.0, 1e-9);
}

namespace {
std::vector<ShearSample> history(const std::vector<std::pair<double, double>>& eq_q) {
  std::vector<ShearSample> h;
  for (auto [e, q] : eq_q) h.push_back({e, -0.1 * e, e, 0.1, q});  // gamma = eps_q, dilating slightly
  return h;
}
}  // namespace

TEST(YieldPoint, IsTheFirstRigidPeakNotALaterLargerMaximum) {
  // A rigid rise to 0.06 by eps_q 1e-4, softening to 0.02, and a collapse
  // that drives q* up to 0.08 at eps_q 0.19 (the paper-scale test at
  // sigma* 0.2 did this).
  const auto h = history({{0.0, 0.0}, {2e-5, 0.04}, {5e-5, 0.059}, {1e-4, 0.06}, {3e-4, 0.05}, {1e-3, 0.03},
                          {6e-3, 0.02}, {0.05, 0.03}, {0.19, 0.08}, {0.2, 0.07}});
  const YieldPoint y = find_yield(h);
  ASSERT_TRUE(y.found);
  EXPECT_EQ(y.q_star, 0.06);
  EXPECT_EQ(y.eps_q, 1e-4);
  EXPECT_EQ(y.max_q_star, 0.08);
  EXPECT_EQ(y.max_eps_q, 0.19);
  // The plastic increment over [peak, peak + 0.005]: to the row at 6e-3.
  EXPECT_NEAR(y.d_eps_q, 6e-3 - 1e-4, 1e-15);
  EXPECT_NEAR(y.psi_deg, std::asin(0.1) * 180 / M_PI, 1e-9);
}

TEST(YieldPoint, ABlipOnTheRiseIsNotThePeak) {
  // 0.05 at eps_q 2e-5 is a running maximum but 0.061 follows within the window.
  const auto h = history({{0.0, 0.0}, {2e-5, 0.05}, {3e-5, 0.049}, {8e-5, 0.061}, {2e-3, 0.04}, {8e-3, 0.03}});
  EXPECT_EQ(find_yield(h).q_star, 0.061);
  // A rise to the end of the record: no peak within it, the last row.
  const auto rising = history({{0.0, 0.0}, {1e-3, 0.01}, {2e-3, 0.02}, {3e-3, 0.03}});
  EXPECT_EQ(find_yield(rising).q_star, 0.03);
  EXPECT_EQ(find_yield(rising).eps_q, 3e-3);
}
