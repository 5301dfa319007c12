// The solver's flat arrays: one cache line per contact record and per
// constraint, exact capacities, contacts outside the solve, and the two
// instruction-set copies of the sweep giving the same bits.
#include <gtest/gtest.h>

#include "cemcd/sample.hpp"
#include "cemcd/world.hpp"
#include "nlgs.hpp"
#include "same_bits.hpp"
#include "warm_copy.hpp"

using namespace cemcd;
using cemcd::test::same_bits;
using cemcd::test::warm_copy;
using namespace cemcd::detail;

namespace {

// A small dense, fully bonded packing confined by the top wall (as `cemcd bench`),
// solved to a tighter tolerance with a cap, so that a sweep copy's bits matter.
WorldDef packing(long n, unsigned seed) {
  WorldDef def = lattice_packing(n, seed);
  def.solver.tol = 1e-6;
  def.solver.tol_max = 1e-4;
  def.solver.max_iter = 200;
  return def;
}

}  // namespace

TEST(SolverArrays, RecordsAreOneCacheLine) {
  EXPECT_EQ(sizeof(Contact), 64u);
  EXPECT_EQ(sizeof(Constraint), 64u);
  EXPECT_EQ(alignof(Contact), 64u);
  EXPECT_EQ(alignof(Constraint), 64u);
}

TEST(SolverArrays, ContactListIsAllocatedToSize) {
  World w(packing(160, 1));
  EXPECT_GT(w.state().contacts.size(), 300u);
  EXPECT_EQ(w.state().contacts.capacity(), w.state().contacts.size());
  EXPECT_EQ(w.state().disks.x.capacity(), w.state().disks.size());
  EXPECT_EQ(w.state().disks.solver.capacity(), w.state().disks.size() + 2);
}

TEST(SolverArrays, BothSweepCopiesGiveTheSameBits) {
  World w(packing(160, 2));
  w.set_top_wall_stress(300.0);
  for (int k = 0; k < 3; ++k) w.step();
  for (double relax : {1.0, 1.6}) {
    auto [s1, c1] = warm_copy(w.state());
    auto [s2, c2] = warm_copy(w.state());
    const SolveLaws laws = solve_laws(s1);
    for (int k = 0; k < 40; ++k) {
      sweep(s1.contacts, c1, s1.disks.solver, laws, relax);
      sweep_baseline_isa(s2.contacts, c2, s2.disks.solver, laws, relax);
    }
    EXPECT_TRUE(same_bits(s1.disks.solver, s2.disks.solver)) << "relax " << relax;
    EXPECT_TRUE(same_bits(s1.contacts, s2.contacts)) << "relax " << relax;
    // and the sweeps did something
    EXPECT_FALSE(same_bits(s1.disks.solver, w.state().disks.solver));
  }
  std::printf("sweep uses the AVX2 copy: %s\n", sweep_uses_avx2() ? "yes" : "no");
}

TEST(SolverArrays, ContactsOutsideTheSolveCarryNoImpulse) {
  // Two fixed disks touching (nothing can move) and a free one on top.
  WorldDef def;
  def.gravity = {0.0, -9.81};
  def.bonded_law.mu_r = def.unbonded_law.mu_r = 0.0;
  DiskDef a, b, c;
  a.x = 0.0; a.y = 0.0; a.r = 0.005; a.fixed = true;
  b.x = 0.01; b.y = 0.0; b.r = 0.005; b.fixed = true;
  c.x = 0.005; c.y = 0.005 * std::sqrt(3.0) * 2.0 / 2.0 + 1e-12; c.r = 0.005;
  def.disks = {a, b, c};
  World w(def);
  WorldState s = w.state();
  ASSERT_EQ(s.contacts.size(), 3u);
  for (Contact& ct : s.contacts) ct.impulse[0] = ct.impulse[1] = ct.impulse[2] = 1.0;
  std::vector<Constraint> cs;
  prepare(s, cs);
  ASSERT_EQ(cs.size(), 3u);
  EXPECT_EQ(count_active(cs), 2u);
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Contact& ct = s.contacts[k];
    const bool both_fixed = (s.disks.flags[ct.i] & kFixed) && (s.disks.flags[ct.j] & kFixed);
    EXPECT_EQ(cs[k].a < 0, both_fixed);
    if (both_fixed) {
      EXPECT_EQ(ct.impulse[0], 0.0);
      EXPECT_EQ(ct.impulse[1], 0.0);
      EXPECT_EQ(ct.impulse[2], 0.0);
    } else {
      EXPECT_EQ(ct.impulse[0], 1.0);
      EXPECT_EQ(ct.impulse[2], 0.0) << "no rolling resistance: no rolling impulse";
    }
  }
}
