// The step's problem as the methods newton and nlgs_proximal solve it: one
// proximal step from the warm start (docs/solver.md, "The problem solved").
//
// Why: the rigid problem of a step is not well posed in a hyperstatic
// packing. Its impulses are fixed only up to a self-stress (the null space
// of H^T), and the gap and creep biases of a dense packing are not all
// compatible, so it may have no solution with bounded impulses: the NLGS
// then drifts (its impulses grow sweep after sweep, extrapolate.hpp), and
// solutions with very different self-stresses, and so different friction
// bounds and velocities, satisfy the law to 1e-9 (docs/solver.md).
// The proximal problem applies every contact's law to
//   u~ = u + Gamma (P - P_w),   Gamma_jj = W_jj / proximal_stiffness,
// P_w the last step's impulses: a contact takes the change of its impulse
// over the step as a stiff spring (stiffness proximal_stiffness / (W_jj
// dt^2) per unit of mass; its overlap under load ~ 1 / proximal_stiffness of
// the step's relative motion). Its solution is unique where the rigid one is
// and exists where the rigid one does not; as proximal_stiffness grows it
// tends to the rigid solution nearest to the warm start. At a steady load
// (P = P_w) it is exactly rigid: u~ = u.
#pragma once

#include <vector>

#include "cemcd/accuracy.hpp"
#include "cemcd/state.hpp"
#include "../constraints.hpp"
#include "../nlgs.hpp"

namespace cemcd::detail {

struct ProximalProblem {
  std::vector<double> warm;   // P_w, 3 per contact, N s/m, N s/m, N s
  std::vector<double> gamma;  // Gamma_jj, 3 per contact (0 outside the solve)
};

// P_w: the last step's impulses, as prepare() left them, before the warm
// start scales them (solver.warm_start < 1 changes where the iteration
// starts, not the problem).
void proximal_center(ProximalProblem& p, const std::vector<Contact>& contacts, const std::vector<Constraint>& cs);
// Gamma for this step's constraints (after proximal_center).
void proximal_begin(ProximalProblem& p, const std::vector<Constraint>& cs, const std::vector<SolverBody>& bodies,
                    double stiffness);

// The exact local solution of contact k's proximal law given all other impulses.
LocalSolution proximal_local_solution(const ProximalProblem& p, std::size_t k, const Contact& ct,
                                      const Constraint& c, const std::vector<SolverBody>& bodies,
                                      const SolveLaws& laws);

// One Gauss-Seidel sweep of the proximal law over the contacts in index order.
void proximal_sweep(const ProximalProblem& p, std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                    std::vector<SolverBody>& bodies, const SolveLaws& laws);

// The natural-map residual (cemcd/accuracy.hpp) of the proximal law; with
// p = nullptr, of the rigid law.
NaturalMapResidual natural_map(const ProximalProblem* p, const std::vector<Contact>& contacts,
                               const std::vector<Constraint>& cs, const std::vector<SolverBody>& bodies,
                               const SolveLaws& laws);

}  // namespace cemcd::detail
