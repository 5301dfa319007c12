// A world run from Python: built from a checked case (or restored from a
// run's checkpoint), advanced through the case's stages one time step at a
// time with the same calls, in the same order, as `cemcd run`'s stage
// runners (cli/stage_*.cpp), so the state after each step is the same bits.
// No files are written here (run_case does that: py_module.cpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "case_file.hpp"
#include "cemcd/world.hpp"
#include "cemcd/observe.hpp"
#include "run_book.hpp"

namespace cemcd::py {

class Simulation {
 public:
  // The world of the case, as `cemcd run` builds it (InputError on a world
  // the core refuses: overlaps, disks outside the walls, ...).
  explicit Simulation(cli::LoadedCase loaded);
  // The state saved in a checkpoint file, with where its run was (stage,
  // step in it). With a case, its stages go on from there (the case must be
  // the one the checkpoint was written by, as for --resume); without one, the
  // world has no stages left and steps with the settings it has.
  static Simulation from_checkpoint(const std::filesystem::path& file, std::optional<cli::LoadedCase> loaded);

  // One time step of the current stage (its first step begins the stage, as
  // cemcd::begin_stage); once every stage is done, a plain world step.
  // Returns true if the step ended its stage. A "steps" stage of 0 steps
  // ends without a step (returns true, no step taken: see steps_taken).
  bool step();
  std::int64_t steps_taken() const { return steps_taken_; }  // by this object, all calls

  World& world() { return *world_; }
  const World& world() const { return *world_; }
  const cli::RunBook& book() const { return book_; }
  bool has_case() const { return loaded_.has_value(); }
  const cli::LoadedCase& loaded() const { return *loaded_; }
  std::size_t n_stages() const { return loaded_ ? loaded_->def.stages.size() : 0; }
  std::size_t stage_index() const { return static_cast<std::size_t>(book_.stage_index); }
  bool stages_done() const { return stage_index() >= n_stages(); }
  // The kind of the current stage ("" once all are done).
  std::string stage_kind() const;
  // Shear strain of the current (or last begun) protocol stage since its start.
  std::optional<double> stage_gamma() const;

  // What a series.csv row of the present state holds (the strains from the
  // current protocol stage's start, else from the case start).
  Observation observe() const;
  double stress_scale_pa() const;
  double d_mean_m() const;

 private:
  Simulation() = default;
  void after_step();
  void finish_stage();

  std::optional<cli::LoadedCase> loaded_;
  std::optional<World> world_;
  cli::RunBook book_;
  std::int64_t steps_taken_ = 0;
};

}  // namespace cemcd::py
