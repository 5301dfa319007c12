// A case as plain data: what a case file (plus --set overrides) defines.
// Filled by case_file.cpp through the key registry (keys.cpp); read by the run
// driver (run_case.cpp). No parsing or I/O here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cemcd/types.hpp"

namespace cemcd::cli {

// One [[stage]] of a case. `kind` selects the runner (run_case.cpp); each kind
// reads only the fields the key registry lists for it.
struct StageDef {
  std::string kind;          // "steps" (more kinds: see keys.cpp)
  std::int64_t steps = 0;    // kind "steps": number of time steps to run
};

// [output]
struct OutputDef {
  // A series.csv row every this many steps of a stage (and always at a stage's
  // end). Empty: each stage kind's default (1 for "steps").
  std::optional<std::int64_t> every_steps;
};

struct CaseDef {
  std::string source;   // where the case came from (file path), for messages
  WorldDef world;       // handed to cemcd::World as is
  // Scale of p*, q* and sigma*, Pa. Default: h * sigma_a of the paper's
  // bonded law (ContactLaw{}: 0.1 * 30 kPa = 3 kPa) whatever the case's own
  // [contact] law, so a cohesionless case is normalised like the cemented
  // ones (SPEC 3). 0: p*, q* are undefined (written empty).
  double stress_scale_pa = ContactLaw{}.h * ContactLaw{}.sigma_a;
  std::vector<StageDef> stages;
  OutputDef output;
};

}  // namespace cemcd::cli
