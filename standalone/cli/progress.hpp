// A progress line on stderr for long runs, at most every `interval_s` of wall
// clock: stage (number and kind), step of the stage, gamma (shear stages),
// simulated time, NLGS sweeps of the last step, wall-clock time elapsed and
// left. Time left: for a shear stage from the rate of gamma (to gamma_max),
// for a "steps" stage from the rate of steps; for the other stages (their end
// is a criterion) an upper bound where they have a max_time (at the rate of
// simulated time), else unknown. Rates are over the stage's recent intervals,
// weighted by exp(-age / kRateWindow_s).
// Wall-clock figures go to this line only, never into the result files.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

namespace cemcd::cli {

// Where a stage is, for the line.
struct ProgressPoint {
  std::int64_t stage_step = 0;
  std::optional<std::int64_t> stage_steps;  // planned steps of the stage ("steps")
  std::optional<double> gamma;              // shear: the stage's gamma ...
  double gamma_max = 0.0;                   // ... and where it stops
  double time_s = 0.0;                      // simulated time, s
  std::optional<double> time_limit_s;       // simulated time at which max_time stops the stage, s
  int iterations = 0;                       // NLGS sweeps of the last step
};

// The window of the rates, s of wall clock.
constexpr double kRateWindow_s = 1800.0;

class Progress {
 public:
  explicit Progress(std::ostream& log, double interval_s = 2.0);

  // After each step; prints only if interval_s has passed since the last line.
  void update(const std::string& stage_label, const ProgressPoint& at);
  // A new stage starts: the rates of the last one do not apply.
  void new_stage();

  double elapsed_s() const;

 private:
  using Clock = std::chrono::steady_clock;
  std::ostream& log_;
  double interval_s_;
  Clock::time_point start_, last_;  // of the run, of the last line
  // Where the stage was at the last line (or at its first step seen): the rates.
  bool have_ref_ = false;
  Clock::time_point ref_time_;
  std::int64_t ref_step_ = 0;
  double ref_gamma_ = 0.0;
  double ref_sim_time_ = 0.0;
  // Since then: wall time and progress, summed over the lines with decaying weights.
  double sum_wall_ = 0.0, sum_gamma_ = 0.0, sum_steps_ = 0.0, sum_sim_ = 0.0;
};

}  // namespace cemcd::cli
