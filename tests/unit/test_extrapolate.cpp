// The drift follower (src/extrapolate.hpp) on impulse sequences written by
// hand: a geometric convergence goes to its limit in one move (Aitken), a
// translation moves by alpha_max, changes that turn do not move, and every
// move ends inside the admissible sets.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "extrapolate.hpp"

using namespace cemcd;
using namespace cemcd::detail;

namespace {

// Two bonded contacts in the solve (l = 0.01 m, the paper's initial law)
// and one outside it.
struct Fixture {
  std::vector<Contact> contacts = std::vector<Contact>(3);
  std::vector<Constraint> cs = std::vector<Constraint>(3);
  SolveLaws laws;
  DriftState st;
  Fixture() {
    laws.mu_s[0] = laws.mu_s[1] = 0.3;
    laws.mu_r[0] = 0.0;
    laws.mu_r[1] = 0.0167;
    laws.h = 0.1;
    laws.sigma_a = 30e3;
    laws.dt = 1e-6;  // f_a dt = 3e-5 N s/m, the size of the impulses below
    for (int k = 0; k < 2; ++k) {
      contacts[k].bonded = 1;
      cs[k].a = 2 * k;
      cs[k].b = 2 * k + 1;
      cs[k].l = 0.01;
    }
    drift_begin(st, contacts.size());
  }
  double fa_dt() const { return laws.h * 0.01 * laws.sigma_a * laws.dt; }  // 3e-5 N s/m
  void set(const std::vector<double>& p) {
    for (std::size_t k = 0; k < contacts.size(); ++k)
      for (int q = 0; q < 3; ++q) contacts[k].impulse[q] = p[3 * k + q];
  }
  // Feed sweeps 1..4 of a cycle with the impulses seq(sweep); true if the last one moved.
  template <class F>
  bool cycle(F seq, double alpha_max) {
    bool moved = false;
    for (int sweep = 1; sweep <= kDriftPeriod; ++sweep) {
      set(seq(sweep));
      moved = follow_drift(st, sweep, contacts, cs, laws, alpha_max);
    }
    return moved;
  }
};

}  // namespace

TEST(DriftMoves, GeometricConvergenceGoesToItsLimitInOneMove) {
  Fixture f;
  const std::vector<double> limit = {2e-5, 1e-6, 1e-9, 4e-5, -2e-6, 0.0, 0.0, 0.0, 0.0};
  const std::vector<double> e = {1e-6, 2e-7, 1e-10, -1e-6, 3e-7, 0.0, 0.0, 0.0, 0.0};
  const double rho = 0.95;
  auto seq = [&](int k) {
    std::vector<double> p(9);
    for (int q = 0; q < 9; ++q) p[q] = limit[q] + e[q] * std::pow(rho, k);
    return p;
  };
  ASSERT_TRUE(f.cycle(seq, 1000.0));
  EXPECT_EQ(f.st.moves, 1);
  EXPECT_NEAR(f.st.sweeps_skipped, rho / (1.0 - rho), 1e-6);
  for (int k = 0; k < 3; ++k)
    for (int q = 0; q < 3; ++q) EXPECT_NEAR(f.contacts[k].impulse[q], limit[3 * k + q], 1e-15) << k << " " << q;
}

TEST(DriftMoves, TranslationMovesByAlphaMaxAndLandsOnTheCone) {
  Fixture f;
  // Contact 0 loads along its normal (stays inside), contact 1 slides
  // tangentially: after the move it sits on its Coulomb bound.
  const double d[6] = {1e-7, 0.0, 0.0, 0.0, 1e-6, 0.0};
  auto seq = [&](int k) {
    std::vector<double> p(9, 0.0);
    p[0] = 1e-5 + k * d[0];
    p[3] = 1e-5;
    p[4] = k * d[4];
    return p;
  };
  ASSERT_TRUE(f.cycle(seq, 50.0));
  EXPECT_NEAR(f.st.sweeps_skipped, 50.0, 1e-12);
  EXPECT_NEAR(f.contacts[0].impulse[0], 1e-5 + (4 + 50) * d[0], 1e-18);
  const double S1 = 1e-5 + f.fa_dt();
  EXPECT_NEAR(f.contacts[1].impulse[1], 0.3 * S1, 1e-18);  // 54 sweeps of 1e-6 are past mu S = 1.2e-5
  EXPECT_EQ(f.contacts[2].impulse[0], 0.0);  // outside the solve: untouched
}

TEST(DriftMoves, ChangesThatTurnDoNotMove) {
  Fixture f;
  auto seq = [&](int k) {
    std::vector<double> p(9, 0.0);
    p[0] = 1e-5 + (k % 2 ? 1e-7 : -1e-7);  // oscillates: cosine -1
    p[3] = 1e-5;
    return p;
  };
  EXPECT_FALSE(f.cycle(seq, 50.0));
  EXPECT_EQ(f.st.moves, 0);
  EXPECT_EQ(f.contacts[0].impulse[0], 1e-5 - 1e-7);  // as the last sweep left it
}

TEST(DriftMoves, MoveEndsInsideEveryAdmissibleSet) {
  Fixture f;
  // A move far past every bound: opening beyond the tensile threshold,
  // sliding and rolling beyond theirs.
  const std::vector<double> d = {-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, 0, 0, 0};
  f.set({0, 0, 0, 0, 0, 0, 0, 0, 0});
  move_along(f.contacts, f.cs, f.laws, d.data(), 1e-4);
  const double fa = f.fa_dt();
  EXPECT_DOUBLE_EQ(f.contacts[0].impulse[0], -fa);  // at full tension
  EXPECT_DOUBLE_EQ(f.contacts[0].impulse[1], 0.0);
  EXPECT_DOUBLE_EQ(f.contacts[0].impulse[2], 0.0);
  const double S = 1e-4 + fa, mur_l = 0.0167 * 0.01;
  EXPECT_DOUBLE_EQ(f.contacts[1].impulse[0], 1e-4);
  EXPECT_DOUBLE_EQ(f.contacts[1].impulse[1], -0.3 * S);
  EXPECT_DOUBLE_EQ(f.contacts[1].impulse[2], mur_l * S);
}
