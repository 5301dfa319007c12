// Stage kind "steps": run stage.steps time steps with the world as it is.
#include "stages.hpp"

namespace cemcd::cli {

void run_steps_stage(StageContext& ctx, const StageDef& stage) {
  const std::int64_t every = ctx.output_every(1);
  for (std::int64_t k = 1; k <= stage.steps; ++k) {
    ctx.step();
    if (k % every == 0 && k != stage.steps) ctx.record();
  }
  ctx.record();  // the stage's end (also for steps = 0)
}

std::optional<std::int64_t> steps_stage_length(const StageDef& stage) { return stage.steps; }

}  // namespace cemcd::cli
