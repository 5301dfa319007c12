#include "progress.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace cemcd::cli {

Progress::Progress(std::ostream& log, double interval_s)
    : log_(log), interval_s_(interval_s), start_(Clock::now()), last_(start_) {}

double Progress::elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void Progress::new_stage() { have_ref_ = false; }

void Progress::update(const std::string& stage_label, const ProgressPoint& at) {
  const Clock::time_point now = Clock::now();
  if (!have_ref_) {  // the stage's first step seen (fresh or resumed): the rates count from here
    have_ref_ = true;
    ref_time_ = now;
    ref_step_ = at.stage_step;
    ref_gamma_ = at.gamma.value_or(0.0);
    ref_sim_time_ = at.time_s;
  }
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (since_last < interval_s_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Time left at the rate of the last interval: the cost of a step changes
  // as contacts form, so the rate since the start would mislead.
  const double span = std::chrono::duration<double>(now - ref_time_).count();
  std::string left = "time left unknown";
  if (at.gamma && span > 0.0) {
    const double rate = (*at.gamma - ref_gamma_) / span;  // gamma per second of wall clock
    if (rate > 0.0) left = fmt::format("~{:.0f} s left in this stage", (at.gamma_max - *at.gamma) / rate);
  } else if (at.stage_steps && at.stage_step > ref_step_ && span > 0.0) {
    left = fmt::format("~{:.0f} s left in this stage", span / static_cast<double>(at.stage_step - ref_step_) *
                                                            static_cast<double>(*at.stage_steps - at.stage_step));
  } else if (at.time_limit_s && span > 0.0 && at.time_s > ref_sim_time_) {
    const double rate = (at.time_s - ref_sim_time_) / span;  // simulated s per s of wall clock
    left = fmt::format("at most ~{:.0f} s left in this stage (max_time; less at its criterion)",
                       std::max(0.0, *at.time_limit_s - at.time_s) / rate);
  }
  last_ = now;
  ref_time_ = now;
  ref_step_ = at.stage_step;
  ref_gamma_ = at.gamma.value_or(0.0);
  ref_sim_time_ = at.time_s;
  const std::string of = at.stage_steps ? fmt::format("/{}", *at.stage_steps) : std::string();
  const std::string gamma =
      at.gamma ? fmt::format(", gamma = {:.4f}/{:g}", *at.gamma, at.gamma_max) : std::string();
  log_ << fmt::format("cemcd: {}: step {}{}{}, t = {:.6g} s, {} sweeps, {:.0f} s elapsed, {}\n", stage_label,
                      at.stage_step, of, gamma, at.time_s, at.iterations, elapsed, left)
       << std::flush;
}

}  // namespace cemcd::cli
