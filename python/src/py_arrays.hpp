// numpy arrays of a world's bodies, contacts and state. Each array is a
// read-only view (strided where a field sits in a struct) into a buffer the
// arrays own together: the core's own report vector (World::disks(),
// World::contacts()) or one copy of the state (WorldState) taken at the call,
// so the arrays stay valid after later steps and nothing is copied per array.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "cemcd/protocol.hpp"
#include "cemcd/world.hpp"
#include "cemcd/observe.hpp"

namespace cemcd::py {
namespace pb = pybind11;

// id, x, y, theta, vx, vy, w, r, flags: one entry per disk, by id (m, rad, m/s, rad/s).
pb::dict disk_arrays(const World& world);
// The contacts that touch, carry a force or are bonded (World::contacts):
// i, j (ids; -1 bottom wall, -2 top wall), n (k x 2), point, branch (k x 2,
// m), fn, ft (N/m), m (N), gap, l (m), bonded.
pb::dict contact_arrays(const World& world);
// The whole state (WorldState), one copy: "disks" (internal order: id, x,
// y, theta, r, flags, vx, vy, w, inv_mass, inv_inertia), "contacts" (every
// persistent contact: i, j internal indices, id_i, id_j, shift, bonded,
// anchor, impulse (k x 3: normal N s/m, tangential N s/m, rolling N s),
// gap0 (m), point_b, ref_a (k x 2, m), creep_t, creep_r), "walls",
// "counters", "time", "step".
pb::dict state_arrays(const WorldState& state);

pb::dict observation_dict(const Observation& o);
pb::dict step_report_dict(const StepReport& r);
pb::dict stage_progress_dict(const StageProgress& p);

}  // namespace cemcd::py
