// solver.method = "admm": the step's proximal problem (proximal.hpp) by the
// alternating direction method of multipliers on the impulses, with the
// friction cones handled through De Saxce's shifted velocity.
//
// The law of every contact is the complementarity of the impulse, shifted to
// the apex of its cone, P' = P + f_a dt e_n in
//   K = {(s, t, r): |t| <= mu_s s, |r| <= mu_r l s},
// with the shifted proximal velocity u^ = u~ + (mu_s |u~_t| + mu_r l |u~_r|) e_n
// in the dual cone K*. With the shift s frozen, it is the optimality condition
// of a convex problem in P, split as P = z, z in K:
//   P-step: (W + Gamma + R) P = R (z - y) + Gamma P_w - s e_n - q
//   z-step: z = proj_K^R(alpha P + (1 - alpha) z + y)     (R-metric projection)
//   y-step: y <- y + alpha P + (1 - alpha) z_old - z
// R = admm_penalty x diag(W) per row (one unit per row), alpha = admm_relaxation
// (over-relaxation, 1 to 1.9), the shift from the P-step's velocities. The
// P-step never forms W: in the bodies' velocities it is the sparse symmetric
// positive definite system
//   (M + H^T D H) dv = H^T D c,   D = (R + Gamma)^-1,  c = R (z - y) + Gamma P_w - s e_n - q,
//   P = D (c - H dv),
// factorized once per step (velocity_system.hpp): each iteration is one
// forward and back substitution, so a load crosses the whole sample in one
// iteration instead of diffusing contact by contact as in the NLGS.
// Stops when the natural-map residual of z (checked every check_every
// iterations, with the velocities rebuilt from z) is below tol and tol_max,
// or after max_iter iterations; the estimate is the relative velocity change
// between two checks. On exit the impulses are z (in their cones).
#pragma once

#include <vector>

#include "cemcd/state.hpp"
#include "cone.hpp"
#include "velocity_system.hpp"

namespace cemcd::detail {

struct AdmmScratch {
  VelocitySystem sys;
  std::vector<double> R, D;             // per row: penalty and (R + Gamma)^-1
  std::vector<double> q;                // per row: local velocity at the free velocities, with biases
  std::vector<double> z, y, P, c, f, hdv;  // per row
  std::vector<double> shift;            // per contact: mu_s |u~_t| + mu_r l |u~_r|, m/s
  std::vector<double> rhs, dv;          // per dof
  std::vector<SolverBody> at_check;     // velocities at the last check

  std::size_t bytes() const;
};

}  // namespace cemcd::detail
