// Nonlinear Gauss-Seidel over the contact constraints (Jean-Moreau contact
// dynamics). Each stage is a free function over flat arrays: prepare, warm
// start, sweep, check, store. The sweep never touches disk objects.
#pragma once

#include <vector>

#include "cemcd/state.hpp"
#include "constraints.hpp"

namespace cemcd::detail {

// Build the constraints of this step from the persistent contacts, in an
// order where consecutive updates rarely share a body. Impulses of the last
// step are the starting guess.
void prepare(const WorldState& s, std::vector<Constraint>& out);

// Apply the starting impulses to the free velocities.
void warm_start(const std::vector<Constraint>& cs, std::vector<SolverBody>& bodies);

// One Gauss-Seidel pass: each contact's local problem solved exactly against
// the current velocities; only the change of its accumulated impulse is
// applied, scaled by the relaxation factor (1: plain NLGS; 1 < relax < 2:
// successive over-relaxation, projected back into the admissible set).
void sweep(std::vector<Constraint>& cs, std::vector<SolverBody>& bodies, double relax = 1.0);

// Convergence, measured without changing anything: the change each contact's
// local solve would make now, relative to the mean impulse (LMGC90 QM/MAX).
struct Residual {
  double qm = 0.0;   // sqrt(mean |dP|^2) / mean |P|
  double max = 0.0;  // max |dP| / mean |P|
  int open = 0, stick = 0, slide = 0, roll = 0;  // status counts
};
Residual check(const std::vector<Constraint>& cs, const std::vector<SolverBody>& bodies);

// Copy the accumulated impulses back into the persistent contacts.
void store(const std::vector<Constraint>& cs, WorldState& s);

}  // namespace cemcd::detail
