#include "py_sim.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "cemcd/measure.hpp"
#include "cemcd/protocol.hpp"
#include "checkpoint.hpp"

namespace cemcd::py {
namespace {

// The world of a `sample.from` case, as run_case.cpp's world_from_start: the
// saved state with the case's laws, kinetics, solver and gravity.
World world_from_start(const cli::CaseDef& def) {
  World world(WorldState(*def.start->world));
  world.set_laws(def.world.bonded_law, def.world.unbonded_law);
  world.set_kinetics(def.world.kinetics);
  world.set_settings(settings_of(def.world));
  world.set_gravity(def.world.gravity);
  return world;
}

double mean_diameter(const WorldState& s) {
  double sum = 0.0;
  for (double r : s.disks.r) sum += 2.0 * r;
  return s.disks.size() ? sum / static_cast<double>(s.disks.size()) : 0.0;
}

}  // namespace

Simulation::Simulation(cli::LoadedCase loaded) : loaded_(std::move(loaded)) {
  const cli::CaseDef& def = loaded_->def;
  if (def.start) {
    world_.emplace(world_from_start(def));
    book_.protocol = def.start->protocol;
    book_.protocol.creep_saved = false;  // the case's own creep correction (run_case.cpp)
  } else {
    world_.emplace(def.world);
  }
  book_.y_wall0_m = sample_height(*world_);
  book_.bonds_at_start = count_contacts(*world_).bonded;
}

Simulation Simulation::from_checkpoint(const std::filesystem::path& file, std::optional<cli::LoadedCase> loaded) {
  cli::Checkpoint c;
  try {
    c = cli::read_checkpoint(file);
  } catch (const cli::CheckpointError& e) {
    throw InputError("checkpoint", fmt::format("cannot read {}: {}", file.string(), e.what()));
  }
  if (loaded) {
    if (c.case_hash != loaded->case_hash && c.case_hash != loaded->case_hash_as_spelled)
      throw InputError("checkpoint", fmt::format("{} was written by another case (the resolved case differs: give "
                                                 "the case and the --set options it ran with)",
                                                 file.string()));
    const std::size_t n_disks =
        loaded->def.start ? loaded->def.start->world->disks.size() : loaded->def.world.disks.size();
    if (c.book.stage_index > loaded->def.stages.size() || c.world.disks.size() != n_disks)
      throw InputError("checkpoint", fmt::format("{} does not match the case's stages or disks", file.string()));
  }
  if (c.world.disks.solver.size() != c.world.disks.size() + 2)
    throw InputError("checkpoint", fmt::format("{} holds no usable disks", file.string()));
  Simulation s;
  s.loaded_ = std::move(loaded);
  s.world_.emplace(std::move(c.world));
  s.book_ = std::move(c.book);
  if (!s.loaded_) s.book_.stage_index = 0;  // no stages to go on with
  return s;
}

std::string Simulation::stage_kind() const { return stages_done() ? "" : loaded_->def.stages[stage_index()].kind; }

std::optional<double> Simulation::stage_gamma() const {
  if (book_.progress.height0 <= 0.0) return std::nullopt;
  return cemcd::stage_gamma(*world_, book_.progress);
}

void Simulation::after_step() {
  // As cli::StageContext::after_step, without the messages.
  const StepReport& report = world_->last_report();
  book_.last = last_step_of(*world_);
  ++book_.stage_steps_done;
  ++steps_taken_;
  cli::StepTally& tally = book_.tally;
  ++tally.steps;
  tally.max_iterations = std::max(tally.max_iterations, static_cast<std::int32_t>(report.iterations));
  tally.sum_iterations += report.iterations;
  if (!report.converged) ++tally.unconverged_steps;
}

void Simulation::finish_stage() {
  ++book_.stage_index;
  book_.stage_begun = false;
  book_.stage_steps_done = 0;
}

bool Simulation::step() {
  if (stages_done()) {
    world_->step();
    after_step();
    return false;
  }
  const cli::CaseDef& def = loaded_->def;
  const cli::StageDef& stage = def.stages[stage_index()];
  if (!cli::is_protocol_kind(stage.kind)) {  // "steps" (cli/stage_steps.cpp)
    if (!book_.stage_begun) {
      book_.stage_begun = true;
      book_.stage_steps_done = 0;
      book_.stage_time0_s = world_->time();
    }
    if (book_.stage_steps_done >= stage.steps) {
      finish_stage();
      return true;
    }
    world_->step();
    after_step();
    if (book_.stage_steps_done < stage.steps) return false;
    finish_stage();
    return true;
  }
  // aggregate, densify, confine, shear (cli/stage_protocol.cpp, stage_shear.cpp)
  if (!book_.stage_begun) {
    book_.progress = begin_stage(*world_, stage.spec, def.laws, book_.protocol);
    book_.stage_begun = true;
    book_.stage_steps_done = 0;
    book_.stage_time0_s = world_->time();
  }
  if (book_.progress.done) {
    finish_stage();
    return true;
  }
  const bool done = advance_stage(*world_, stage.spec, def.laws, book_.progress);
  after_step();
  if (done) finish_stage();
  return done;
}

Observation Simulation::observe() const {
  ObserveRef ref;
  ref.stress_scale_pa = stress_scale_pa();
  ref.d_mean_m = d_mean_m();
  const bool in_protocol_stage = book_.stage_begun && !stages_done() && cli::is_protocol_kind(stage_kind());
  if (in_protocol_stage) {
    ref.y_wall0_m = book_.progress.height0;
    ref.x_shift0_m = book_.progress.x_shift0;
  } else {
    ref.y_wall0_m = book_.y_wall0_m;
  }
  return cemcd::observe(*world_, ref, book_.last);
}

double Simulation::stress_scale_pa() const { return loaded_ ? loaded_->def.stress_scale_pa : ProtocolLaws{}.stress_scale; }

double Simulation::d_mean_m() const { return loaded_ ? loaded_->def.laws.d_mean : mean_diameter(world_->state()); }

}  // namespace cemcd::py
