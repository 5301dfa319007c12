// World::Impl: the plain state plus scratch rebuilt from it.
#pragma once

#include <vector>

#include "cemcd/world.hpp"
#include "constraints.hpp"
#include "parts.hpp"
#include "solver/solver.hpp"

namespace cemcd {

struct World::Impl {
  WorldState s;
  // scratch, derived from s (never saved)
  std::vector<detail::Constraint> constraints;
  // The free velocities of the step (a solver rebuilds the velocities from
  // them and the impulses) and what the solvers keep between steps.
  std::vector<SolverBody> free_bodies;
  detail::SolverScratch solver;
  std::function<void(const SolveProgress&)> observer;  // benchmarks: World::set_solve_observer
  // solver.threads >= 2: this step's split of the contacts (parts.hpp).
  detail::Parts parts;
  StepReport report;
  double top_wall_force_y = 0.0;  // N/m, last step
  bool neighbours_valid = false;  // false: rebuild before the next solve
};

}  // namespace cemcd
