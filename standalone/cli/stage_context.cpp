#include "stage_context.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "observe.hpp"

namespace cemcd::cli {
namespace {
constexpr int kMaxIterWarnings = 10;  // then unconverged steps are only counted
}

StageContext::StageContext(World& world, const CaseDef& def, SeriesWriter& series, Progress& progress,
                           std::ostream& log)
    : world_(world), def_(def), series_(series), progress_(progress), log_(log),
      y_wall0_m_(wall_height(world)) {}

void StageContext::begin_stage(std::size_t index, const StageDef& stage,
                               std::optional<std::int64_t> planned_steps) {
  stage_ = &stage;
  stage_index_ = index;
  stage_label_ = fmt::format("stage {}/{} {}", index + 1, def_.stages.size(), stage.kind);
  stage_planned_ = planned_steps;
  stage_steps_done_ = 0;
}

std::int64_t StageContext::output_every(std::int64_t kind_default_steps) const {
  return def_.output.every_steps.value_or(kind_default_steps);
}

StepReport StageContext::step() {
  const StepReport report = world_.step();
  ++stage_steps_done_;
  ++tally_.steps;
  tally_.max_iterations = std::max(tally_.max_iterations, report.iterations);
  tally_.sum_iterations += report.iterations;
  if (!report.converged) {
    ++tally_.unconverged_steps;
    if (warnings_printed_ < kMaxIterWarnings) {
      log_ << fmt::format(
          "cemcd: warning: step {} ({}): NLGS stopped at solver.max_iter = {} without converging "
          "(residual_qm = {:.3g}, residual_max = {:.3g})\n",
          world_.step_index(), stage_label_, report.iterations, report.residual_qm, report.residual_max);
      if (++warnings_printed_ == kMaxIterWarnings)
        log_ << "cemcd: warning: further unconverged steps are only counted (summary.json: unconverged_steps)\n";
    }
  }
  progress_.update(stage_label_, stage_steps_done_, stage_planned_, world_.time(), report.iterations,
                   tally_.steps);
  return report;
}

void StageContext::record() { series_.write(observe(world_, y_wall0_m_, def_.stress_scale_pa), stage_->kind); }

}  // namespace cemcd::cli
