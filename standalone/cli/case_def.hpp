// A case as plain data: what a case file (plus --set overrides) defines.
// Filled by case_file.cpp through the key registry (keys.cpp); read by the run
// driver (run_case.cpp). No parsing or I/O here.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cemcd/protocol.hpp"
#include "cemcd/sample.hpp"
#include "cemcd/state.hpp"
#include "cemcd/types.hpp"

namespace cemcd::cli {

// One [[stage]] of a case. `kind` selects the runner (run_case.cpp); each kind
// reads only the fields the key registry lists for it.
struct StageDef {
  std::string kind;          // "steps", "aggregate", "densify", "confine", "shear"
  std::int64_t steps = 0;    // kind "steps": number of time steps to run
  // The protocol kinds: the core's stage settings (kind set from `kind` when
  // the case is checked; the criteria keys write their fields, the defaults
  // are StageSpec's).
  StageSpec spec;
};

// True for the paper's protocol kinds (aggregate, densify, confine, shear).
bool is_protocol_kind(const std::string& kind);
// The core's kind of a protocol kind name; throws std::logic_error otherwise.
StageKind protocol_kind(const std::string& kind);

// [output]
struct OutputDef {
  // A series.csv row every this many steps of a stage (and always at a stage's
  // end). Empty: each stage kind's default (1 for "steps", 100 for aggregate,
  // densify, confine; shear: every 0.005 of gamma).
  std::optional<std::int64_t> every_steps;
  // Shear stages: a series row every step while the stage's gamma is below
  // this (dimensionless; 0: none), so that a peak within its first steps is
  // resolved; beyond it, the rows of `every` or every 0.005 of gamma.
  double every_step_to_gamma = 0.0;
  // Layer height of profile.csv and of the band, m. Empty: <d>.
  std::optional<double> layer_height_m;
  // checkpoint.bin every this many steps (world step index), and at each
  // stage's end; 0: no checkpoint at all.
  std::int64_t checkpoint_every = 2000;
  // VTK frames (vtk/*.vtp) every this many steps (world step index); 0: only
  // at the end of each stage.
  std::int64_t vtk_every = 0;
};

// [sample] from = "DIR": the case starts from the final state of an earlier
// run, read from DIR/checkpoint.bin when the case is checked (case_file.cpp).
struct SampleStart {
  std::string from;                   // as written (relative to the case file's folder, or absolute)
  std::filesystem::path checkpoint;   // the resolved DIR/checkpoint.bin
  std::uint64_t checkpoint_hash = 0;  // FNV-1a of its bytes (recorded in the resolved case)
  std::shared_ptr<const WorldState> world;  // the saved world (disks, contacts, bonds, walls, time)
  ProtocolState protocol;             // the saved protocol state (test_started)
  double d_mean = 0.0;                // mean diameter of the saved disks, m
};

struct CaseDef {
  std::string source;   // where the case came from (file path), for messages
  WorldDef world;       // handed to cemcd::World as is ([sample] fills its disks and box)
  // [sample]: a generated sample instead of [[disk]] (generate_sample).
  std::optional<SampleDef> sample;
  // [sample] from = "DIR": the text of the key while the case is read; once
  // checked, `start` holds the saved state and `sample` is empty.
  std::optional<std::string> sample_from;
  std::optional<SampleStart> start;
  // [construction], [initial], [residual]: the protocol's laws. Their
  // stress_scale and d_mean are set from stress_scale_pa and the disks when
  // the case is checked.
  ProtocolLaws laws;
  // Scale of p*, q* and sigma*, Pa. Default: h * sigma_a of the paper's
  // initial law (ProtocolLaws{}: 0.1 * 30 kPa = 3 kPa) whatever the case's own
  // laws, so a cohesionless case is normalised like the cemented ones
  // (docs/model.md, "Measurements"). 0: p*, q* are undefined (written empty; not allowed with
  // protocol stages).
  double stress_scale_pa = ProtocolLaws{}.stress_scale;
  std::vector<StageDef> stages;
  OutputDef output;
};

}  // namespace cemcd::cli
