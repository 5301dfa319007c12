// The state a CemcdEngine keeps beside its YADE attributes, shared by its two
// source files (CemcdYade.cpp: the scene <-> World glue; CemcdPython.cpp: the
// Python methods). Not installed: internal to the plugin.
#pragma once

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "CemcdYade.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/world.hpp"

namespace yade {

struct CemcdEngineImpl {
	std::unique_ptr<cemcd::World> world;
	bool                          stage_active = false;
	cemcd::StageSpec              spec;
	cemcd::StageProgress          progress;
	cemcd::ProtocolState          protocol;
	cemcd::ProtocolLaws           laws;
	double                        ref_height  = 0.0; // strain reference of rows outside a stage
	double                        ref_x_shift = 0.0;
	shared_ptr<CemcdMat>          mat; // the disks' material (parameters read every step)
	bool                          stress_mode_applied = false;
};

// A Real attribute's "not set" (YADE's NaN convention).
inline double nan() { return std::numeric_limits<double>::quiet_NaN(); }

// Errors reach Python as RuntimeError, prefixed with the engine's name.
[[noreturn]] inline void fail(const std::string& what) { throw std::runtime_error("CemcdEngine: " + what); }

} // namespace yade
