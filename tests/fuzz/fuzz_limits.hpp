// What the fuzz targets cap before they step a world: the loop counts of
// the solver, so that every input runs in milliseconds (a slow input is
// reported by libFuzzer as a timeout, not a finding of ours).
#pragma once

#include <algorithm>

#include "cemcd/types.hpp"

namespace cemcd::fuzz {

inline SolverSettings capped(SolverSettings s) {
  s.max_iter = std::min(s.max_iter, 50);
  s.threads = std::min(s.threads, 2);
  s.newton_sweeps = std::min(s.newton_sweeps, 5);
  s.newton_max_solves = std::min(s.newton_max_solves, 5);
  return s;
}

}  // namespace cemcd::fuzz
