#include "stage_context.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cemcd/protocol.hpp"
#include "checkpoint.hpp"
#include "cemcd/observe.hpp"
#include "profile_output.hpp"
#include "vtk_output.hpp"

namespace cemcd::cli {
namespace {
constexpr int kMaxIterWarnings = 10;  // then unconverged steps are only counted
}

StageContext::StageContext(World& world, const CaseDef& def, RunBook& book, RunFiles& files, Progress& progress,
                           std::ostream& log, RunControl control)
    : world_(world), def_(def), book_(book), files_(files), progress_(progress), log_(log), control_(control) {}

void StageContext::begin_stage(std::size_t index) {
  stage_index_ = index;
  stage_label_ = fmt::format("stage {}/{} {}", index + 1, def_.stages.size(), def_.stages[index].kind);
  progress_.new_stage();
}

void StageContext::mark_begun() {
  book_.stage_begun = true;
  book_.stage_steps_done = 0;
  book_.stage_time0_s = world_.time();
  book_.stage_breaks = BreakTally{};
  book_.shear_breaks.clear();
  book_.shear_start_fabric.clear();
}

void StageContext::count_breaks() {
  const WorldState& s = world_.state();
  const bool shear = stage().kind == "shear";
  const double y0 = s.bottom.y, height = s.top.y - s.bottom.y;
  for (const BondBreak& b : s.last_breaks) {
    ++book_.stage_breaks.by_cause[static_cast<int>(b.cause)];
    if (shear && height > 0.0)
      book_.shear_breaks.push_back({static_cast<float>((b.y - y0) / height), static_cast<std::uint8_t>(b.cause)});
  }
}

std::int64_t StageContext::output_every(std::int64_t kind_default_steps) const {
  return def_.output.every_steps.value_or(kind_default_steps);
}

StepReport StageContext::step() {
  const StepReport report = world_.step();
  after_step();
  return report;
}

void StageContext::after_step(std::optional<double> gamma, double gamma_max) {
  const StepReport& report = world_.last_report();
  book_.last = last_step_of(world_);
  count_breaks();
  ++book_.stage_steps_done;
  StepTally& tally = book_.tally;
  ++tally.steps;
  tally.max_iterations = std::max(tally.max_iterations, static_cast<std::int32_t>(report.iterations));
  tally.sum_iterations += report.iterations;
  if (!report.converged) {
    ++tally.unconverged_steps;
    if (book_.warnings_printed < kMaxIterWarnings) {
      log_ << fmt::format(
          "cemcd: warning: step {} ({}): the solver ({}) stopped at solver.max_iter = {} without converging "
          "(residual_qm = {:.3g}, residual_max = {:.3g})\n",
          world_.step_index(), stage_label_, method_name(world_.state().solver.method), report.iterations,
          report.residual_qm, report.residual_max);
      if (++book_.warnings_printed == kMaxIterWarnings)
        log_ << "cemcd: warning: further unconverged steps are only counted (summary.json: unconverged_steps)\n";
    }
  }
  ProgressPoint at;
  at.stage_step = book_.stage_steps_done;
  if (stage().kind == "steps") at.stage_steps = stage().steps;
  at.gamma = gamma;
  at.gamma_max = gamma_max;
  at.time_s = world_.time();
  if (stage().kind != "steps") {
    const double max_time = stage_max_time(stage().spec, book_.progress);
    if (std::isfinite(max_time)) at.time_limit_s = book_.progress.time0 + max_time;
  }
  at.iterations = report.iterations;
  progress_.update(stage_label_, at);
}

ObserveRef StageContext::observe_ref() const {
  ObserveRef ref;
  ref.stress_scale_pa = def_.stress_scale_pa;
  ref.d_mean_m = def_.laws.d_mean;
  if (is_protocol_kind(stage().kind)) {
    // Protocol stages: strains from the stage start (compression positive).
    ref.y_wall0_m = book_.progress.height0;
    ref.x_shift0_m = book_.progress.x_shift0;
  } else {
    ref.y_wall0_m = book_.y_wall0_m;
  }
  return ref;
}

Observation StageContext::observe() const { return cemcd::observe(world_, observe_ref(), book_.last); }

void StageContext::record() { record(observe()); }

void StageContext::record(const Observation& o) {
  files_.series.stream() << series_row(o, stage().kind);
  ++book_.series_rows;
}

void StageContext::write_profile(const std::vector<Layer>& layers, double gamma, double x_wall) {
  if (!files_.profile) return;
  const WorldState& s = world_.state();
  write_profile_rows(files_.profile->stream(), stage_index_, gamma, layers, s.bottom.y, s.top.y - s.bottom.y,
                     x_wall, book_.shear_breaks);
  ++book_.profile_rows;
}

void StageContext::checkpoint() {
  book_.series_bytes = files_.series.flush();
  book_.profile_bytes = files_.profile ? files_.profile->flush() : 0;
  write_checkpoint(files_.out_dir / "checkpoint.bin", files_.case_hash, world_.state(), book_);
}

void StageContext::between_steps() { at_step_end(false); }

void StageContext::finish_stage(std::string record) {
  book_.stage_records.push_back(std::move(record));
  ++book_.stage_index;
  book_.stage_begun = false;
  book_.stage_steps_done = 0;
  at_step_end(true);
}

void StageContext::at_step_end(bool stage_end) {
  const std::int64_t step = world_.step_index();
  const std::int64_t vtk_every = def_.output.vtk_every;
  const bool new_frame = book_.vtk_frames.empty() || book_.vtk_frames.back().step != step;
  if (new_frame && (stage_end || (vtk_every > 0 && step % vtk_every == 0))) {
    write_vtk_frame(files_.out_dir, world_);
    book_.vtk_frames.push_back({step, world_.time()});
    write_vtk_collections(files_.out_dir, book_.vtk_frames);
  }
  const std::int64_t every = def_.output.checkpoint_every;
  const bool stop = control_.stop_after_steps && step == *control_.stop_after_steps;
  const int signal = control_.interrupt ? static_cast<int>(*control_.interrupt) : 0;
  if (stop || signal || (every > 0 && (stage_end || step % every == 0))) checkpoint();
  if (stop || signal) throw StopRequested(signal);
}

}  // namespace cemcd::cli
