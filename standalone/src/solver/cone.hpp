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

}  // namespace cemcd::detail
