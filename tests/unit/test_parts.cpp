// The split of the contacts for a multi-threaded sweep (src/parts.hpp): the
// parts share no body, every contact in the solve is swept exactly once, the
// separator is small, and the parts give the same bits on threads as one
// after the other (sweep and convergence check).
#include <gtest/gtest.h>

#include <cstring>
#include <set>

#include "cemcd/sample.hpp"
#include "cemcd/world.hpp"
#include "nlgs.hpp"
#include "parts.hpp"
#include "same_bits.hpp"
#include "warm_copy.hpp"

using namespace cemcd;
using cemcd::test::same_bits;
using cemcd::test::warm_copy;
using namespace cemcd::detail;

namespace {

// A dense, fully bonded 400-disk packing confined by the top wall (as `cemcd
// bench`), a few steps in: the top wall carries contacts, the bottom is fixed.
World confined(unsigned seed) {
  WorldDef def = lattice_packing(400, seed);
  def.solver.tol = 1e-6;
  def.solver.tol_max = 1e-4;
  def.solver.max_iter = 200;
  World w(def);
  w.set_top_wall_stress(300.0);
  for (int k = 0; k < 3; ++k) w.step();
  return w;
}

bool same_residual(const Residual& a, const Residual& b) {
  return std::memcmp(&a.qm, &b.qm, sizeof a.qm) == 0 && std::memcmp(&a.max, &b.max, sizeof a.max) == 0 &&
         a.open == b.open && a.stick == b.stick && a.slide == b.slide && a.roll == b.roll;
}

}  // namespace

TEST(Parts, EveryContactIsSweptOnceAndThePartsShareNoBody) {
  World w = confined(4);
  WorldState s = w.state();
  std::vector<Constraint> cs;
  prepare(s, cs);
  const std::size_t n_active = count_active(cs);
  ASSERT_GT(n_active, 900u);
  for (const int P : {2, 3, 4}) {
    SCOPED_TRACE("parts " + std::to_string(P));
    Parts parts;
    build_parts(s, cs, P, parts);
    ASSERT_EQ(parts.n, P);
    ASSERT_EQ(parts.begin.size(), static_cast<std::size_t>(P) + 1);
    EXPECT_EQ(parts.begin.front(), 0u);
    EXPECT_EQ(parts.begin.back(), cs.size());
    std::vector<int> visits(cs.size(), 0);
    std::vector<std::set<std::int32_t>> bodies(P);
    for (int g = 0; g < P; ++g) {
      EXPECT_LE(parts.begin[g], parts.begin[g + 1]);
      for (std::size_t idx = parts.begin[g]; idx < parts.begin[g + 1]; ++idx) {
        if (!parts.inside[idx]) continue;
        ++visits[idx];
        bodies[g].insert(cs[idx].a);
        bodies[g].insert(cs[idx].b);
      }
      EXPECT_GT(bodies[g].size(), 400u / P / 2) << "part " << g << " is nearly empty";
    }
    for (const std::uint32_t idx : parts.separator) ++visits[idx];
    for (std::size_t idx = 0; idx < cs.size(); ++idx) {
      EXPECT_EQ(visits[idx], cs[idx].a >= 0 ? 1 : 0) << "contact " << idx;
    }
    for (int g = 0; g < P; ++g)
      for (int h = g + 1; h < P; ++h)
        for (const std::int32_t b : bodies[g]) EXPECT_EQ(bodies[h].count(b), 0u) << "body " << b;
    // The slabs' interfaces only: the contacts are in cell order (rows).
    EXPECT_LT(parts.separator.size(), n_active * static_cast<std::size_t>(P - 1) / 8)
        << parts.separator.size() << " of " << n_active;
  }
}

TEST(Parts, OnThreadsAndOneAfterTheOtherTheSameBits) {
  World w = confined(5);
  for (const double relax : {1.0, 1.6}) {
    SCOPED_TRACE("relax " + std::to_string(relax));
    auto [s1, c1] = warm_copy(w.state());
    auto [s2, c2] = warm_copy(w.state());
    Parts p1, p2;
    build_parts(s1, c1, 2, p1);
    build_parts(s2, c2, 2, p2);
    ASSERT_FALSE(p1.separator.empty());
    const SolveLaws laws = solve_laws(s1);
    for (int k = 0; k < 40; ++k) {
      sweep_parts(s1.contacts, c1, s1.disks.solver, laws, p1, relax, true);
      sweep_parts(s2.contacts, c2, s2.disks.solver, laws, p2, relax, false);
    }
    EXPECT_TRUE(same_bits(s1.disks.solver, s2.disks.solver));
    EXPECT_TRUE(same_bits(s1.contacts, s2.contacts));
    EXPECT_FALSE(same_bits(s1.disks.solver, w.state().disks.solver)) << "the sweeps did nothing";
    const Residual r1 = check_parts(s1.contacts, c1, s1.disks.solver, laws, p1, true);
    const Residual r2 = check_parts(s2.contacts, c2, s2.disks.solver, laws, p2, false);
    EXPECT_TRUE(same_residual(r1, r2));
    // The split check measures what check() measures (another summation order).
    const Residual r0 = check(s1.contacts, c1, s1.disks.solver, laws);
    EXPECT_NEAR(r1.qm, r0.qm, 1e-12 * r0.qm);
    EXPECT_NEAR(r1.max, r0.max, 1e-12 * r0.max);
    EXPECT_EQ(r1.stick + r1.slide + r1.roll + r1.open, r0.stick + r0.slide + r0.roll + r0.open);
    EXPECT_EQ(r1.stick, r0.stick);
  }
}
