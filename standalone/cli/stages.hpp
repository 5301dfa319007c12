// The stage kinds the run driver knows: one runner function each (one file
// each: stage_<kind>.cpp). To add a kind: write its runner, declare it here,
// add it to the table in run_case.cpp, and its keys to keys.cpp.
#pragma once

#include <cstdint>
#include <optional>

#include "case_def.hpp"
#include "stage_context.hpp"

namespace cemcd::cli {

struct StageRunner {
  // Runs the stage to its end; writes series rows through ctx.record(),
  // always one at the stage's end.
  void (*run)(StageContext& ctx, const StageDef& stage);
  // Time steps the stage will take when known in advance (progress estimate).
  std::optional<std::int64_t> (*planned_steps)(const StageDef& stage);
};

// kind "steps": a fixed number of time steps; a row every [output] every
// steps (default 1) and at the end.
void run_steps_stage(StageContext& ctx, const StageDef& stage);
std::optional<std::int64_t> steps_stage_length(const StageDef& stage);

}  // namespace cemcd::cli
