// A contact's cohesive cone and the projection onto it (the admm method's
// z-step, admm.hpp): the impulses P = (P_n, P_t, P_r) with
//   P_n + fa >= 0,  |P_t| <= mu (P_n + fa),  |P_r| <= mur (P_n + fa),
// fa the tensile threshold as an impulse (N s), mu the sliding friction
// coefficient, mur = mu_r l the rolling threshold per unit of S (m).
#pragma once

namespace cemcd::detail {

// The projection of x (3 values: P_n, P_t, P_r) onto the cohesive cone
// {P_n + fa >= 0, |P_t| <= mu (P_n + fa), |P_r| <= mur (P_n + fa)} in the
// metric diag(R); with roll false, P_r is set to 0 (no rolling resistance).
void project_cone(double x[3], const double R[3], double fa, double mu, double mur, bool roll);

// The same with the metric's square roots and the scaled slopes computed
// once (the z-step projects every contact at every iteration).
struct ConeMetric {
  double gn = 1.0, gt = 1.0, gr = 1.0;  // sqrt(R) per row
  double a = 0.0, b = 0.0;              // the slopes mu, mur in the scaled coordinates
  double fa = 0.0;
  bool roll = false;
};
ConeMetric cone_metric(const double R[3], double fa, double mu, double mur, bool roll);
void project_cone(double x[3], const ConeMetric& c);

}  // namespace cemcd::detail
