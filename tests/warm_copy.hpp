// A world's state with its constraints prepared and warm-started, as a step
// has them before its first sweep: what the determinism tests of the sweep
// kernels (two copies, two code paths, the same bits) start from.
#pragma once

#include <vector>

#include "cemcd/state.hpp"
#include "nlgs.hpp"

namespace cemcd::test {

struct WarmCopy {
  WorldState s;
  std::vector<detail::Constraint> c;
};

inline WarmCopy warm_copy(const WorldState& state) {
  WarmCopy w{state, {}};
  detail::prepare(w.s, w.c);
  detail::warm_start(w.s, w.c, w.s.disks.solver);
  return w;
}

}  // namespace cemcd::test
