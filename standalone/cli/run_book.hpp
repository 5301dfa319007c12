// The run driver's bookkeeping as plain data: where the run is (stage, step
// in it), the running tallies, the protocol's progress, the shear history
// the summary is computed from, and what the output files hold. A checkpoint
// saves it with the world's state; a resumed run restores both and goes on
// exactly as the uninterrupted run would.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cemcd/analysis.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/observe.hpp"

namespace cemcd::cli {

// Over the whole run.
struct StepTally {
  std::int64_t steps = 0;
  std::int64_t unconverged_steps = 0;
  std::int32_t max_iterations = 0;
  double sum_iterations = 0.0;
};

// One VTK frame written (vtk/disks_STEP.vtp and vtk/contacts_STEP.vtp).
struct VtkFrame {
  std::int64_t step = 0;
  double time_s = 0.0;
};

// Bond ruptures counted by cause (cemcd::BreakCause order: tension, sliding,
// rolling, mixed, stuck).
struct BreakTally {
  std::int64_t by_cause[kBreakCauses] = {0, 0, 0, 0, 0};
  std::int64_t total() const {
    std::int64_t n = 0;
    for (std::int64_t c : by_cause) n += c;
    return n;
  }
};

// A rupture in a shear stage: how high its contact point was in the sample
// then, (y - y_bottom) / (y_top - y_bottom), and its cause (BreakCause).
struct ShearBreak {
  float height = 0.0f;    // dimensionless, 0 at the bottom wall, 1 at the top
  std::uint8_t cause = 0;
};

struct RunBook {
  // --- where the run is ---
  std::uint64_t stage_index = 0;      // the stage being run; the number of stages once all are done
  bool stage_begun = false;           // the stage's setting is applied (begin_stage done)
  std::int64_t stage_steps_done = 0;  // steps of this stage so far
  double stage_time0_s = 0.0;         // world time at the stage start

  // --- over the run ---
  StepTally tally;
  std::int32_t warnings_printed = 0;  // max_iter warnings printed so far
  std::optional<double> y_wall0_m;    // height of the top wall above the bottom one at the case start
  std::int64_t bonds_at_start = 0;    // bonded contacts when the world was built
  LastStep last;                      // figures of the last step (not in the world's state)

  // --- the protocol ---
  ProtocolState protocol;
  StageProgress progress;             // of the protocol stage being run
  std::int64_t next_row_k = 1;        // shear: next series row once gamma >= k * kShearRowGamma
  std::int64_t next_profile_k = 1;    // shear: next profile once gamma >= k * kProfileGamma
  std::vector<ShearSample> history;   // shear: the stage's series rows (gamma, eps_p, eps_q, p*, q*)
  BreakTally stage_breaks;            // the ruptures of the stage under way, by cause
  std::vector<ShearBreak> shear_breaks;  // shear: every rupture of the stage, where and why
  std::string shear_start_fabric;     // shear: the contact fabric when the stage began (JSON text)

  // --- the output files ---
  std::int64_t series_rows = 0;
  std::int64_t profile_rows = 0;      // profiles written (each has a row per layer)
  std::uint64_t series_bytes = 0;     // size of series.csv.tmp at the checkpoint
  std::uint64_t profile_bytes = 0;    // size of profile.csv.tmp at the checkpoint (0: no such file)
  std::vector<VtkFrame> vtk_frames;
  std::vector<std::string> stage_records;  // summary.json entry of each finished stage, as JSON text
};

inline constexpr double kShearRowGamma = 0.005;  // shear stages: a series row every this much gamma
                                                 // (and every step below [output] every_step_to_gamma)
inline constexpr double kProfileGamma = 0.1;     // shear stages: a profile every this much gamma
inline constexpr std::int64_t kProtocolRowSteps = 100;  // other protocol stages: a row every this many steps

}  // namespace cemcd::cli
