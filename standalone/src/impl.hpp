// World::Impl: the plain state plus scratch rebuilt from it.
#pragma once

#include <vector>

#include "cemcd/world.hpp"
#include "constraints.hpp"

namespace cemcd {

struct World::Impl {
  WorldState s;
  // scratch, derived from s (never saved)
  std::vector<detail::Constraint> constraints;
  StepReport report;
  double top_wall_force_y = 0.0;  // N/m, last step
  bool neighbours_valid = false;  // false: rebuild before the next solve
};

}  // namespace cemcd
