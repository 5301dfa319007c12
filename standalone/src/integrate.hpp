// Time integration of Moreau-Jean's scheme (theta = 1): free velocities from
// external forces before the solve, positions from the end-of-step
// velocities after it.
#pragma once

#include "cemcd/state.hpp"

namespace cemcd::detail {

// v_free = v + dt M^-1 (F_ext + m g) for the free disks; walls get their
// imposed velocities, or (stress-controlled top wall) the imposed force.
void free_velocities(WorldState& s);

// x += dt v, theta += dt w; attached disks follow their wall. Returns the
// largest disk speed, m/s (for the neighbour-list drift bound).
double update_positions(WorldState& s);

// Inverse masses of the solver bodies from radii, flags and wall modes.
void update_inverse_masses(WorldState& s);

}  // namespace cemcd::detail
