// The solve's passes for one step, whichever way the contacts are visited:
// over this step's split (solver.threads >= 2, parts.hpp) or over the whole
// list. World::step() and World::benchmark_sweeps() run the same passes
// through this one choice, so a benchmark measures what a step does.
#pragma once

#include <vector>

#include "cemcd/state.hpp"
#include "constraints.hpp"
#include "nlgs.hpp"
#include "parts.hpp"

namespace cemcd::detail {

struct Passes {
  WorldState& s;
  const std::vector<Constraint>& cs;
  const SolveLaws laws;
  const Parts* parts;  // nullptr: the whole list in the interleaved order

  // Builds this step's split into `scratch` when solver.threads >= 2.
  Passes(WorldState& state, const std::vector<Constraint>& constraints, Parts& scratch)
      : s(state), cs(constraints), laws(solve_laws(state)), parts(nullptr) {
    if (state.solver.threads > 1) {
      build_parts(state, constraints, state.solver.threads, scratch);
      parts = &scratch;
    }
  }

  void warm_start() const {
    if (parts != nullptr) {
      warm_start_parts(s, cs, *parts, s.disks.solver);
    } else {
      detail::warm_start(s, cs, s.disks.solver);
    }
  }

  void sweep() const {
    if (parts != nullptr) {
      sweep_parts(s.contacts, cs, s.disks.solver, laws, *parts, s.solver.relax);
    } else {
      detail::sweep(s.contacts, cs, s.disks.solver, laws, s.solver.relax);
    }
  }

  Residual check() const {
    return parts != nullptr ? check_parts(s.contacts, cs, s.disks.solver, laws, *parts)
                            : detail::check(s.contacts, cs, s.disks.solver, laws);
  }
};

}  // namespace cemcd::detail
