// The admm method's z-step: the projection onto a contact's cohesive cone
// in the metric diag(R) (src/solver/admm.hpp), checked by its optimality
// conditions: the point is in the cone, and x - p lies in the cone's normal
// cone at p (orthogonal to p, and at a non-positive R-product with every
// generator).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/cone.hpp"

namespace {

using cemcd::detail::project_cone;

struct Case {
  double x[3], R[3], fa, mu, mur;
  bool roll;
};

void expect_projection(const Case& c) {
  double p[3] = {c.x[0], c.x[1], c.x[2]};
  project_cone(p, c.R, c.fa, c.mu, c.mur, c.roll);
  const double s = p[0] + c.fa;
  const double scale = std::abs(c.x[0]) + std::abs(c.x[1]) + std::abs(c.x[2]) + c.fa + 1e-300;
  const double eps = 1e-12 * scale;
  ASSERT_GE(s, -eps);
  EXPECT_LE(std::abs(p[1]), c.mu * s + eps);
  if (c.roll) {
    EXPECT_LE(std::abs(p[2]), c.mur * s + eps);
  } else {
    EXPECT_EQ(p[2], 0.0);
  }
  // d = x - p in the R-metric; the shifted point P' = p + fa e_n.
  const double d[3] = {c.R[0] * (c.x[0] - p[0]), c.R[1] * (c.x[1] - p[1]), c.R[2] * (c.x[2] - p[2])};
  const int n = c.roll ? 3 : 2;
  double dot_p = d[0] * s + d[1] * p[1];
  if (c.roll) dot_p += d[2] * p[2];
    // Round-off of the products: |R| |x|^2.
  const double dscale = (c.R[0] + c.R[1] + c.R[2]) * scale * scale;
  EXPECT_NEAR(dot_p, 0.0, 1e-10 * dscale);
  for (int st = -1; st <= 1; st += 2)
    for (int sr = -1; sr <= 1; sr += 2) {
      double g = d[0] + d[1] * st * c.mu;
      if (n == 3) g += d[2] * sr * c.mur;
      EXPECT_LE(g, 1e-10 * (c.R[0] + c.R[1] + c.R[2]) * scale);
    }
}

TEST(AdmmCone, InsideIsUnchanged) {
  double p[3] = {1.0, 0.2, 0.0001};
  const double R[3] = {1.0, 2.0, 3.0};
  project_cone(p, R, 0.0, 0.3, 0.0167 * 0.01, true);
  EXPECT_EQ(p[0], 1.0);
  EXPECT_EQ(p[1], 0.2);
  EXPECT_EQ(p[2], 0.0001);
}

TEST(AdmmCone, PureTensionGoesToTheApex) {
  // A bond pulled beyond its tensile threshold: the apex, P_n = -fa.
  double p[3] = {-5.0, 0.0, 0.0};
  const double R[3] = {1.0, 1.0, 1.0};
  project_cone(p, R, 2.0, 0.3, 0.1, true);
  EXPECT_DOUBLE_EQ(p[0], -2.0);
  EXPECT_EQ(p[1], 0.0);
  EXPECT_EQ(p[2], 0.0);
}

TEST(AdmmCone, SlidingInTheEuclideanMetricIsTheWedgeProjection) {
  // (s, t) = (1, 1), mu = 0.5: the nearest point of t = 0.5 s is lambda (1, 0.5), lambda = 1.5 / 1.25.
  double p[3] = {1.0, 1.0, 7.0};
  const double R[3] = {1.0, 1.0, 1.0};
  project_cone(p, R, 0.0, 0.5, 0.0, false);
  EXPECT_NEAR(p[0], 1.2, 1e-15);
  EXPECT_NEAR(p[1], 0.6, 1e-15);
  EXPECT_EQ(p[2], 0.0);
}

TEST(AdmmCone, RandomPointsSatisfyTheOptimalityConditions) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.01, 10.0);
  for (int k = 0; k < 20000; ++k) {
    Case c;
    for (double& v : c.x) v = u(rng) * std::pow(10.0, 2.0 * u(rng));
    for (double& v : c.R) v = pos(rng) * std::pow(10.0, 3.0 * u(rng));
    c.fa = k % 3 == 0 ? 0.0 : pos(rng) * 0.1;
    c.mu = pos(rng) * 0.1;
    c.mur = pos(rng) * 0.01;
    c.roll = k % 4 != 0;
    SCOPED_TRACE(k);
    expect_projection(c);
    if (HasFailure()) return;
  }
}

}  // namespace
