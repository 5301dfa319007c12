// What a stage runner works with: the world, one time step with its
// bookkeeping (counts, max_iter warnings, progress line) and series rows.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "case_def.hpp"
#include "cemcd/world.hpp"
#include "outputs.hpp"
#include "progress.hpp"

namespace cemcd::cli {

// Over the whole run.
struct StepTally {
  std::int64_t steps = 0;
  std::int64_t unconverged_steps = 0;
  int max_iterations = 0;
  double sum_iterations = 0.0;
};

class StageContext {
 public:
  StageContext(World& world, const CaseDef& def, SeriesWriter& series, Progress& progress, std::ostream& log);

  World& world() { return world_; }
  const CaseDef& case_def() const { return def_; }

  // Called by the driver before each stage.
  void begin_stage(std::size_t index, const StageDef& stage, std::optional<std::int64_t> planned_steps);
  const StageDef& stage() const { return *stage_; }
  std::int64_t stage_steps_done() const { return stage_steps_done_; }

  // Series interval of this stage: [output] every, else the kind's default.
  std::int64_t output_every(std::int64_t kind_default_steps) const;

  // One time step: advance, count, warn when NLGS hit max_iter, progress line.
  StepReport step();
  // A series.csv row of the present state.
  void record();

  const StepTally& tally() const { return tally_; }
  // Height of the top wall above the bottom wall when the context was made
  // (the case start), m: the reference of the strains. Empty without two walls.
  std::optional<double> y_wall0_m() const { return y_wall0_m_; }

 private:
  World& world_;
  const CaseDef& def_;
  SeriesWriter& series_;
  Progress& progress_;
  std::ostream& log_;
  std::optional<double> y_wall0_m_;  // height of the top wall above the bottom one at the case start
  const StageDef* stage_ = nullptr;
  std::size_t stage_index_ = 0;
  std::string stage_label_;
  std::optional<std::int64_t> stage_planned_;
  std::int64_t stage_steps_done_ = 0;
  StepTally tally_;
  int warnings_printed_ = 0;
};

}  // namespace cemcd::cli
