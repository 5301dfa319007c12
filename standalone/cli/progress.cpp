#include "progress.hpp"

#include <fmt/format.h>

namespace cemcd::cli {

Progress::Progress(std::ostream& log, std::optional<std::int64_t> planned_steps, double interval_s)
    : log_(log), planned_steps_(planned_steps), interval_s_(interval_s), start_(Clock::now()), last_(start_) {}

double Progress::elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void Progress::update(const std::string& stage_label, std::int64_t stage_step,
                      std::optional<std::int64_t> stage_steps, double time_s, int iterations,
                      std::int64_t steps_done) {
  const Clock::time_point now = Clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (since_last < interval_s_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Time left at the rate of the last interval: the cost of a step changes
  // as contacts form, so the rate since the start would mislead.
  const std::int64_t recent_steps = steps_done - steps_at_last_;
  std::string left = "time left unknown";
  if (planned_steps_ && recent_steps > 0 && *planned_steps_ >= steps_done)
    left = fmt::format("~{:.0f} s left", since_last / static_cast<double>(recent_steps) *
                                             static_cast<double>(*planned_steps_ - steps_done));
  last_ = now;
  steps_at_last_ = steps_done;
  const std::string of = stage_steps ? fmt::format("/{}", *stage_steps) : std::string();
  log_ << fmt::format("cemcd: {}: step {}{}, t = {:.6g} s, {} sweeps, {:.0f} s elapsed, {}\n", stage_label,
                      stage_step, of, time_s, iterations, elapsed, left)
       << std::flush;
}

}  // namespace cemcd::cli
