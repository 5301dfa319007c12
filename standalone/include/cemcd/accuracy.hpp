// How far an iterate of a step's solve is from a solution: the measures the
// solver benchmark (`cemcd bench --state`) and the tests use. The true error
// is measured against a reference solution, never by a residual alone.
#pragma once

#include <vector>

#include "cemcd/state.hpp"

namespace cemcd {

// M-norm of the velocities of the solver bodies that can move, squared:
// sum of m (vx^2 + vy^2) + I w^2 (a wall along its free axis only), J/m x 2.
double velocity_norm2(const std::vector<SolverBody>& bodies);
// |a - ref|_M / |ref|_M over the bodies of ref that can move (same order), dimensionless.
double relative_velocity_error(const std::vector<SolverBody>& a, const std::vector<SolverBody>& ref);

// The natural-map residual of the contact law (Alart-Curnier form): per
// contact, with S = P_n + f_a dt, S+ = max(S, 0) and rho = 1 / W_jj,
//   r_n = S - max(0, S - rho_n u_n)
//   r_t = P_t - clamp(P_t - rho_t u_t, -mu_s S+, mu_s S+)
//   r_r = (P_r - clamp(P_r - rho_r w_r, -mu_r l S+, mu_r l S+)) / l
// zero exactly when every contact is on its law; relative to the mean
// impulse of the loaded contacts (as the NLGS check), dimensionless.
struct NaturalMapResidual {
  double rms = 0.0;  // sqrt(mean |r|^2) / mean |P|
  double max = 0.0;  // max |r| / mean |P|
};

}  // namespace cemcd
