// The exact local solve: on random blocks, the result satisfies the shifted
// Signorini, Coulomb and rolling conditions (paper Eqs. 5, 6, 8).
#include <gtest/gtest.h>

#include <random>

#include "contact_law.hpp"

using namespace cemcd;
using namespace cemcd::detail;

namespace {

void expect_law(const LocalW& W, const double q[3], double fa, double mu, double mur, bool rolling,
                const double p[3], const std::string& what) {
  double u[3];
  law::local_velocity(W, q, p, u);
  const double S = p[0] + fa;
  const double sp = 1e-9 * (std::abs(q[0]) / W.nn + std::abs(q[1]) / W.tt + fa + 1e-12);
  const double su = 1e-9 * (std::abs(q[0]) + std::abs(q[1]) + std::abs(q[2]) + 1e-12);
  EXPECT_GE(S, -sp) << what;
  EXPECT_GE(u[0], -su) << what;
  EXPECT_LE(std::abs(S * u[0]), sp * su * 1e3 + 1e-9 * std::abs(S) * su + sp * std::abs(u[0])) << what;
  EXPECT_LE(std::abs(p[1]), mu * S + sp) << what;
  if (std::abs(u[1]) > su) {
    EXPECT_NEAR(std::abs(p[1]), mu * S, sp) << what << " slides at the bound";
    EXPECT_LE(p[1] * u[1], 0.0) << what << " friction opposes sliding";
  }
  if (rolling) {
    EXPECT_LE(std::abs(p[2]), mur * S + sp) << what;
    if (std::abs(u[2]) > su) {
      EXPECT_NEAR(std::abs(p[2]), mur * S, sp) << what << " rolls at the bound";
      EXPECT_LE(p[2] * u[2], 0.0) << what << " the couple opposes rolling";
    }
  } else {
    EXPECT_EQ(p[2], 0.0);
  }
}

}  // namespace

TEST(ContactLaw, RandomBlocksSatisfyTheLaw) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.1, 1.0);
  int counts[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 20000; ++trial) {
    SolverBody A, B;
    A.imx = A.imy = pos(rng);
    A.iI = pos(rng) * 4e4;
    if (trial % 3 == 0) {
      B = SolverBody{};  // a wall or fixed disk
      if (trial % 2 == 0) B.imy = pos(rng);  // stress-controlled wall: anisotropic
    } else {
      B.imx = B.imy = pos(rng);
      B.iI = pos(rng) * 4e4;
    }
    const double ang = 3.14159 * u(rng);
    const double ra = 0.002 + 0.006 * pos(rng), rb = B.iI > 0 ? 0.002 + 0.006 * pos(rng) : 0.0;
    const LocalW W = delassus(A, B, std::cos(ang), std::sin(ang), ra, rb);
    const double q[3] = {u(rng), u(rng), 100.0 * u(rng)};
    const double fa = trial % 4 == 0 ? 0.0 : 0.5 * pos(rng) / W.nn;
    const double mu = 0.3 * pos(rng);
    const bool rolling = trial % 5 != 0;
    const double mur = rolling ? 0.0167 * 0.01 * pos(rng) : 0.0;
    double p[3] = {0.0, 0.0, 0.0};
    const Status st = solve_local_exact(W, q, fa, mu, mur, rolling, p);
    ++counts[static_cast<int>(st)];
    expect_law(W, q, fa, mu, mur, rolling, p, "trial " + std::to_string(trial));
    if (HasFailure()) break;
  }
  // Every regime was exercised.
  for (int k = 0; k < 4; ++k) EXPECT_GT(counts[k], 100) << "status " << k;
}

TEST(ContactLaw, InverseBlockSolvesSticking) {
  SolverBody A, B;
  A.imx = A.imy = 2.0;
  A.iI = 3e4;
  B.imx = 0.0;
  B.imy = 1.5;  // a stress-controlled wall: anisotropic, so W_nt != 0
  const LocalW W = delassus(A, B, 0.6, 0.8, 0.005, 0.0);
  const double Wm[3][3] = {{W.nn, W.nt, 0}, {W.nt, W.tt, W.tr}, {0, W.tr, W.rr}};
  for (bool rolling : {true, false}) {
    float k[6];
    invert_block(W, rolling, k);
    const double K[3][3] = {{k[0], k[1], k[2]}, {k[1], k[3], k[4]}, {k[2], k[4], k[5]}};
    const int n = rolling ? 3 : 2;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double s = 0;
        for (int q = 0; q < n; ++q) s += K[i][q] * Wm[q][j];
        EXPECT_NEAR(s, i == j ? 1.0 : 0.0, 1e-5) << "single-precision inverse";
      }
    if (!rolling) {
      EXPECT_EQ(k[2] + k[4] + k[5], 0.0f);
    }
  }
}
