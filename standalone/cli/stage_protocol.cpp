// Stage kinds "aggregate", "densify", "confine": the core's stage
// (cemcd::begin_stage, then cemcd::advance_stage one step at a time) until
// its criterion holds or max_time is reached.
#include "cemcd/protocol.hpp"
#include "stage_summary.hpp"
#include "stages.hpp"

namespace cemcd::cli {

void run_protocol_stage(StageContext& ctx, const StageDef& stage) {
  World& world = ctx.world();
  RunBook& book = ctx.book();
  const ProtocolLaws& laws = ctx.case_def().laws;
  if (!book.stage_begun) {
    book.progress = begin_stage(world, stage.spec, laws, book.protocol);
    ctx.mark_begun();
  }
  const std::int64_t every = ctx.output_every(kProtocolRowSteps);
  while (!book.progress.done) {
    const bool done = advance_stage(world, stage.spec, laws, book.progress);
    ctx.after_step();
    if (done) break;
    if (book.progress.steps % every == 0) ctx.record();
    ctx.between_steps();
  }
  const Observation end = ctx.observe();
  ctx.record(end);
  const StageEnd e{ctx.stage_index(), &stage, ctx.stage_steps_done(), book.stage_time0_s, end, book.stage_breaks};
  ctx.finish_stage(protocol_stage_record(world, e, ctx.case_def(), book.progress));
}

std::optional<std::int64_t> unknown_length(const StageDef&) { return std::nullopt; }

}  // namespace cemcd::cli
