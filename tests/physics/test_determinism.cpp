// The same definition gives bit-identical states; renumbering into cell
// order does not change physics (the contact forces are frame independent).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "helpers.hpp"
#include "same_bits.hpp"

using namespace cemcd;
using namespace cemcd::test;

namespace {

WorldDef settling_box(unsigned seed) {
  WorldDef def = base_def();
  def.gravity = {0.0, -9.81};
  def.periodic_width = 0.2;
  def.bottom_wall = 0.0;
  def.top_wall = 0.5;
  def.solver.tol = 1e-6;
  def.solver.tol_max = 1e-4;
  def.solver.max_iter = 500;
  def.bonded_law.mu_r = 0.0167;
  def.bonded_law.h = 0.1;
  def.bonded_law.sigma_a = 30e3;
  def.kinetics.creation = BondCreation::Always;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int row = 0; row < 10; ++row)
    for (int col = 0; col < 12; ++col) {
      DiskDef d = disk(0.008 + col * 0.016, 0.01 + row * 0.016, 0.003 + 0.004 * u(rng));
      d.vx = 0.05 * (u(rng) - 0.5);
      d.vy = 0.05 * (u(rng) - 0.5);
      def.disks.push_back(d);
    }
  return def;
}

}  // namespace

TEST(Determinism, SameDefinitionSameBits) {
  // One thread, and the sweep split in two parts run on two threads.
  for (const int threads : {1, 2}) {
    SCOPED_TRACE("solver.threads = " + std::to_string(threads));
    WorldDef def = settling_box(7);
    def.solver.threads = threads;
    World w1(def), w2(def);
    for (int k = 0; k < 300; ++k) {
      w1.step();
      w2.step();
    }
    const WorldState &a = w1.state(), &b = w2.state();
    EXPECT_TRUE(same_bits(a.disks.x, b.disks.x));
    EXPECT_TRUE(same_bits(a.disks.y, b.disks.y));
    EXPECT_TRUE(same_bits(a.disks.theta, b.disks.theta));
    ASSERT_EQ(a.contacts.size(), b.contacts.size());
    EXPECT_EQ(std::memcmp(a.contacts.data(), b.contacts.data(), a.contacts.size() * sizeof(Contact)), 0);
    EXPECT_GT(a.counters.bonds_formed, 0);
  }
}

TEST(Determinism, RestoredStateContinuesIdentically) {
  WorldDef def = settling_box(3);
  def.solver.threads = 2;  // the split's scratch is rebuilt from the state too
  World w1(def);
  for (int k = 0; k < 150; ++k) w1.step();
  World w2(WorldState(w1.state()));  // as a checkpoint would
  for (int k = 0; k < 150; ++k) {
    w1.step();
    w2.step();
  }
  EXPECT_TRUE(same_bits(w1.state().disks.x, w2.state().disks.x));
  EXPECT_TRUE(same_bits(w1.state().disks.y, w2.state().disks.y));
  ASSERT_EQ(w1.state().contacts.size(), w2.state().contacts.size());
  EXPECT_EQ(std::memcmp(w1.state().contacts.data(), w2.state().contacts.data(),
                        w1.state().contacts.size() * sizeof(Contact)),
            0);
}
