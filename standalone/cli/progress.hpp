// A progress line on stderr for long runs, at most every `interval_s` of wall
// clock: stage, step, simulated time, NLGS sweeps, estimated time left.
// Wall-clock figures go to this line only, never into the result files.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

namespace cemcd::cli {

class Progress {
 public:
  // planned_steps: steps of the whole case when known (for the time left).
  Progress(std::ostream& log, std::optional<std::int64_t> planned_steps, double interval_s = 2.0);

  // After each step; prints only if interval_s has passed since the last line.
  void update(const std::string& stage_label, std::int64_t stage_step, std::optional<std::int64_t> stage_steps,
              double time_s, int iterations, std::int64_t steps_done);

  double elapsed_s() const;

 private:
  using Clock = std::chrono::steady_clock;
  std::ostream& log_;
  std::optional<std::int64_t> planned_steps_;
  double interval_s_;
  Clock::time_point start_, last_;
  std::int64_t steps_at_last_ = 0;
};

}  // namespace cemcd::cli
