#include "progress.hpp"

#include <algorithm>
#include <cmath>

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
    sum_wall_ = sum_gamma_ = sum_steps_ = sum_sim_ = 0.0;
  }
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (since_last < interval_s_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Time left at the stage's recent rate: wall time and progress summed over
  // the intervals since the stage's first step seen, each weighted by
  // exp(-age / kRateWindow_s). The cost of a step changes as contacts form, so
  // the rate since the start would mislead; the last interval alone jumps:
  // 60 successive lines of the paper-scale cohesionless shear at sigma* 0.02
  // gave from 96,733 s to 1.1e8 s (a 2-s interval in which gamma hardly
  // moved), quartiles 136,296 / 178,375 / 243,599 s.
  const double span = std::chrono::duration<double>(now - ref_time_).count();
  const double keep = std::exp(-span / kRateWindow_s);
  sum_wall_ = sum_wall_ * keep + span;
  sum_gamma_ = sum_gamma_ * keep + (at.gamma.value_or(0.0) - ref_gamma_);
  sum_steps_ = sum_steps_ * keep + static_cast<double>(at.stage_step - ref_step_);
  sum_sim_ = sum_sim_ * keep + (at.time_s - ref_sim_time_);
  std::string left = "time left unknown";
  if (at.gamma && sum_wall_ > 0.0) {
    const double rate = sum_gamma_ / sum_wall_;  // gamma per second of wall clock
    if (rate > 0.0) left = fmt::format("~{:.0f} s left in this stage", (at.gamma_max - *at.gamma) / rate);
  } else if (at.stage_steps && sum_steps_ > 0.0 && sum_wall_ > 0.0) {
    left = fmt::format("~{:.0f} s left in this stage",
                       sum_wall_ / sum_steps_ * static_cast<double>(*at.stage_steps - at.stage_step));
  } else if (at.time_limit_s && sum_wall_ > 0.0 && sum_sim_ > 0.0) {
    const double rate = sum_sim_ / sum_wall_;  // simulated s per s of wall clock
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
