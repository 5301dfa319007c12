// Stage kind "steps": run stage.steps time steps with the world as it is.
#include "stage_summary.hpp"
#include "stages.hpp"

namespace cemcd::cli {

void run_steps_stage(StageContext& ctx, const StageDef& stage) {
  if (!ctx.book().stage_begun) ctx.mark_begun();
  const std::int64_t every = ctx.output_every(1);
  for (std::int64_t k = ctx.stage_steps_done() + 1; k <= stage.steps; ++k) {
    ctx.step();
    if (k == stage.steps) break;
    if (k % every == 0) ctx.record();
    ctx.between_steps();
  }
  const Observation end = ctx.observe();
  ctx.record(end);  // the stage's end (also for steps = 0)
  StageEnd e{ctx.stage_index(), &stage, ctx.stage_steps_done(), ctx.book().stage_time0_s, end,
             ctx.book().stage_breaks};
  ctx.finish_stage(steps_stage_record(ctx.world(), e));
}

std::optional<std::int64_t> steps_stage_length(const StageDef& stage) { return stage.steps; }

}  // namespace cemcd::cli
