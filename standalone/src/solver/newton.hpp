// solver.method = "newton": the step's proximal problem (proximal.hpp)
// solved by projected Newton iterations on a sequence of convex problems,
// with the sparse LDL^T of the bodies' velocity system (Eigen's
// SimplicialLDLT, AMD ordering).
//
// Outer (Tresca): with the friction bounds frozen at S_bar = S of the present
// impulses, the proximal problem is the strictly convex box-constrained QP
//   min f(P) = 1/2 P.W P + q.P + 1/2 (P - P_w).Gamma (P - P_w)
//   s.t. P_n >= -f_a dt, |P_t| <= mu_s S_bar, |P_r| <= mu_r l S_bar,
// whose gradient is u~ = u + Gamma (P - P_w) and whose KKT conditions are
// the contact law with those bounds. Its solution gives new normal impulses;
// S_bar moves half-way to them, until it stops moving: then the law's own
// (Coulomb) bounds hold.
// Inner (Bertsekas' projected Newton): the rows at a bound with the gradient
// pushing out are held (or moved down their scaled gradient onto it); the
// others, the free rows F, take the Newton step of f, which in the
// velocities is the symmetric positive definite system
//   (M + H_F^T Gamma_F^-1 H_F) dv = -H_F^T Gamma_F^-1 g_F,
//   d_F = -Gamma_F^-1 (g_F + H_F dv);
// then P <- proj(P + theta d) with Armijo's rule on f. Never singular,
// whatever the hyperstatic network (the mass matrix is in it); the matrix is
// refactorized only when the free set changes. f decreases at every step,
// so each inner problem converges (to round-off) whatever the start.
// Converged: an outer iteration whose inner problem needed no step and whose
// bounds did not move; the estimate is the last step's relative velocity
// change (M-norm, against velocity_scale2).
#pragma once

#include <cstdint>
#include <vector>

#include "cemcd/state.hpp"
#include "velocity_system.hpp"

namespace cemcd::detail {

struct NewtonScratch {
  VelocitySystem sys;                   // K = M + H_F^T Gamma_F^-1 H_F and its factor
  std::vector<std::uint8_t> free, free_factored;  // per row (3 per contact): free this iteration / in the factor
  std::vector<double> weight;           // per row: 1 / Gamma_jj on the free rows, 0 on the others
  std::vector<double> rhs, dv;          // per dof
  std::vector<double> g, q, d, f;       // per row: gradient u~, local free velocity, Newton direction, H^T's weights
  std::vector<double> S_bar;            // per contact: the Tresca problem's S
  std::vector<double> p_start;          // per row: impulses at a line search's start
  std::vector<SolverBody> v_start;      // velocities at a line search's start

  std::size_t bytes() const;
};

}  // namespace cemcd::detail
