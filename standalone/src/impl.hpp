// World::Impl: the plain state plus scratch rebuilt from it.
#pragma once

#include <vector>

#include "cemcd/world.hpp"
#include "constraints.hpp"
#include "extrapolate.hpp"
#include "parts.hpp"

namespace cemcd {

struct World::Impl {
  WorldState s;
  // scratch, derived from s (never saved)
  std::vector<detail::Constraint> constraints;
  // solver.extrapolate > 0: the free velocities of the step (the velocities
  // are rebuilt from them after a move along the drift) and the drift.
  std::vector<SolverBody> free_bodies;
  detail::DriftState drift;
  // solver.threads >= 2: this step's split of the contacts (parts.hpp).
  detail::Parts parts;
  StepReport report;
  double top_wall_force_y = 0.0;  // N/m, last step
  bool neighbours_valid = false;  // false: rebuild before the next solve
};

}  // namespace cemcd
