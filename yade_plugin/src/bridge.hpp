// Plain C++ glue between the cemcd core and the YADE classes: no YADE header
// here (this file compiles in seconds; the YADE translation unit is slow).
//  - EngineSnapshot: everything CemcdEngine must keep across O.save/O.load,
//    encoded as hex text (safe in YADE's XML and binary archives), with a
//    CRC-64 so that a damaged save is refused, not restored.
//  - Force vectors of a contact for YADE's force container.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cemcd/protocol.hpp"
#include "cemcd/world.hpp"

namespace cemcd::yade_bridge {

// What the engine keeps besides the YADE scene (the World's full state, the
// protocol stage in progress and the strain reference of its rows).
struct EngineSnapshot {
  WorldState state;
  bool stage_active = false;
  StageSpec spec;
  StageProgress progress;
  ProtocolState protocol;
  ProtocolLaws laws;
  double ref_height = 0.0;   // m: height of the top wall above the bottom wall at the strain reference
  double ref_x_shift = 0.0;  // m: top wall's x shift at the reference
};

// Hex text of the snapshot ("cemcd-yade-3:" prefix, the core's state codec,
// "~" and its CRC-64 at the end); decode checks the CRC before anything else
// and throws std::runtime_error on anything it did not write, damaged or
// truncated, and on versions 1-2 (raw struct copies of older plugins).
std::string encode(const EngineSnapshot& s);
EngineSnapshot decode(const std::string& text);

// Forces of one contact (from World::contacts()) in the plane: on j (fj) and
// on i (-fj); torques with the core's lever arms (the radii) plus the
// rolling couple m (on i; -m on j).
struct ContactForces {
  double fx = 0.0, fy = 0.0;  // on j, N/m
  double ti = 0.0, tj = 0.0;  // torques on i and j, N
};
ContactForces contact_forces(const ContactView& c, double ri, double rj);
}  // namespace cemcd::yade_bridge
