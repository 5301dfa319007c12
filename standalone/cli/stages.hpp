// The stage kinds the run driver knows: one runner function each (one file
// per family: stage_steps.cpp, stage_protocol.cpp, stage_shear.cpp). To add
// a kind: write its runner, declare it here, add it to the table in
// run_case.cpp, and its keys to keys.cpp.
//
// A runner runs its stage to the end from wherever the run's book says it
// is (a resumed run re-enters it mid-stage), writes series rows through
// ctx.record() (always one at the stage's end), calls ctx.between_steps()
// after every step that does not end the stage and ctx.finish_stage() at
// the end.
#pragma once

#include <cstdint>
#include <optional>

#include "case_def.hpp"
#include "stage_context.hpp"

namespace cemcd::cli {

struct StageRunner {
  void (*run)(StageContext& ctx, const StageDef& stage);
  // Time steps the stage will take when known in advance (progress estimate).
  std::optional<std::int64_t> (*planned_steps)(const StageDef& stage);
};

// kind "steps": a fixed number of time steps; a row every [output] every
// steps (default 1) and at the end.
void run_steps_stage(StageContext& ctx, const StageDef& stage);
std::optional<std::int64_t> steps_stage_length(const StageDef& stage);

// kinds "aggregate", "densify", "confine" (cemcd::begin_stage /
// advance_stage until the stage's criterion or max_time); a row every
// [output] every steps (default 100) and at the end.
void run_protocol_stage(StageContext& ctx, const StageDef& stage);

// kind "shear": up to gamma_max; a row whenever gamma passes the next
// multiple of 0.005 (or every [output] every steps) and at the end; a
// profile (profile.csv) at every 0.1 of gamma and at the end.
void run_shear_stage(StageContext& ctx, const StageDef& stage);

// Protocol stages: their length is a criterion, not known in advance.
std::optional<std::int64_t> unknown_length(const StageDef& stage);

}  // namespace cemcd::cli
