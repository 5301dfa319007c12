// What a stage runner works with: the world, the run's bookkeeping (RunBook),
// one time step with its tallies (counts, max_iter warnings, progress line),
// series rows, profile rows, and what happens between two steps and at a
// stage's end (VTK frames, checkpoints, --stop-after-steps).
//
// A runner is resumable: it reads where the stage is from the book
// (stage_begun, stage_steps_done, progress) and goes on from there, so the
// same runner serves a fresh run and a resumed one.
#pragma once

#include <csignal>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "case_def.hpp"
#include "cemcd/analysis.hpp"
#include "cemcd/world.hpp"
#include "outputs.hpp"
#include "progress.hpp"
#include "run_book.hpp"
#include "streamed_file.hpp"

namespace cemcd::cli {

// The files the run writes while it goes on.
struct RunFiles {
  std::filesystem::path out_dir;
  StreamedFile series;                  // series.csv
  std::optional<StreamedFile> profile;  // profile.csv, when the case has a shear stage
  std::uint64_t case_hash = 0;          // of the resolved case, stored in each checkpoint
};

struct RunControl {
  // Debug/test: after this world step, write a checkpoint and stop as if
  // killed (the streamed files stay under their temporary names).
  std::optional<std::int64_t> stop_after_steps;
  // Non-zero once SIGINT / SIGTERM arrived: checkpoint after this step and stop.
  const volatile std::sig_atomic_t* interrupt = nullptr;
};

// Thrown when --stop-after-steps is reached or a signal arrived (after the checkpoint).
struct StopRequested : std::exception {
  int signal = 0;  // 0: --stop-after-steps
  explicit StopRequested(int sig = 0) : signal(sig) {}
  const char* what() const noexcept override { return signal ? "interrupted" : "stopped (--stop-after-steps)"; }
};

class StageContext {
 public:
  StageContext(World& world, const CaseDef& def, RunBook& book, RunFiles& files, Progress& progress,
               std::ostream& log, RunControl control);

  World& world() { return world_; }
  const CaseDef& case_def() const { return def_; }
  RunBook& book() { return book_; }

  // Called by the driver before each stage (also when resuming inside it).
  void begin_stage(std::size_t index);
  std::size_t stage_index() const { return stage_index_; }
  const StageDef& stage() const { return def_.stages[stage_index_]; }
  // The stage's setting is applied (after cemcd::begin_stage for protocol kinds).
  void mark_begun();
  std::int64_t stage_steps_done() const { return book_.stage_steps_done; }

  // Series interval of this stage in steps: [output] every, else the kind's default.
  std::int64_t output_every(std::int64_t kind_default_steps) const;

  // One time step: world.step(), then after_step().
  StepReport step();
  // After a step taken by the runner (e.g. through cemcd::advance_stage):
  // counts (steps, the step's bond ruptures by cause), warns when NLGS hit
  // max_iter, progress line (gamma: shear).
  void after_step(std::optional<double> gamma = std::nullopt, double gamma_max = 0.0);

  // Strain reference and scales of this stage's rows.
  ObserveRef observe_ref() const;
  Observation observe() const;
  // A series.csv row of the present state (or of `o`).
  void record();
  void record(const Observation& o);
  // A profile (profile.csv rows) of the present state; x_wall: the top
  // wall's displacement since the shear start, m.
  void write_profile(const std::vector<Layer>& layers, double gamma, double x_wall);

  // After a step that did not end the stage: a VTK frame every
  // [output] vtk_every steps, a checkpoint every checkpoint_every steps,
  // the --stop-after-steps stop.
  void between_steps();
  // The stage is over: its summary.json entry (JSON text); then a VTK frame,
  // a checkpoint, the --stop-after-steps stop.
  void finish_stage(std::string record);

  // Writes checkpoint.bin now (streamed files flushed, their sizes recorded).
  void checkpoint();

 private:
  void at_step_end(bool stage_end);
  // The last step's ruptures (WorldState::last_breaks) into the book: by
  // cause for the stage, and in a shear stage each with its height.
  void count_breaks();

  World& world_;
  const CaseDef& def_;
  RunBook& book_;
  RunFiles& files_;
  Progress& progress_;
  std::ostream& log_;
  RunControl control_;
  std::size_t stage_index_ = 0;
  std::string stage_label_;
};

}  // namespace cemcd::cli
