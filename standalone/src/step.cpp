// One time step, top to bottom: detect, prepare, warm start, solve, store,
// integrate, bonds.
#include <algorithm>
#include <array>
#include <cmath>

#include "bonds.hpp"
#include "detect.hpp"
#include "geometry.hpp"
#include "impl.hpp"
#include "integrate.hpp"
#include "nlgs.hpp"
#include "passes.hpp"
#include "solver/solver.hpp"

namespace cemcd {

StepReport World::step() {
  Impl& m = *impl_;
  WorldState& s = m.s;
  const SolverSettings& st = s.solver;

  // 1. detect: rebuild the neighbour list once the disks may have moved by
  //    half the margin since the last rebuild.
  if (!m.neighbours_valid || s.counters.drift > 0.5 * detail::detection_margin(s)) {
    // The last step's scratch is spent (prepare rebuilds it to the new
    // list): released first, so that the rebuild's peak (old and new contact
    // lists side by side) does not add to it.
    std::vector<detail::Constraint>().swap(m.constraints);
    detail::rebuild_contacts(s);
    m.neighbours_valid = true;
  }

  // 2. free velocities, 3. prepare, 4. warm start (from solver.warm_start of
  //    the last step's impulses)
  detail::free_velocities(s);
  m.free_bodies = s.disks.solver;
  detail::prepare(s, m.constraints);
  if (st.method != SolverMethod::Nlgs) detail::proximal_center(m.solver.proximal, s.contacts, m.constraints);
  if (st.warm_start != 1.0) detail::scale_impulses(s, st.warm_start);
  const detail::Passes passes(s, m.constraints, m.parts);
  passes.warm_start();
  const std::size_t n_active = detail::count_active(m.constraints);

  // 5. solve, by solver.method (solver/solver.hpp)
  const detail::SolveInput input{s, m.constraints, passes, m.free_bodies, n_active, m.solver, &m.observer};
  StepReport rep = detail::solve(input);
  if (m.observer) {
    SolveProgress done;
    done.sweeps = rep.iterations;
    done.solves = rep.solves;
    done.factorizations = rep.factorizations;
    done.estimate = rep.velocity_estimate;
    done.solved = true;
    m.observer(done);
  }
  if (!rep.converged) ++s.counters.unconverged_steps;
  rep.n_constraints = static_cast<int>(n_active);

  // 6. store: the impulses are already in the contacts (those outside the
  //    solve carry none); the bonds' creep
  detail::store(m.constraints, s);
  m.top_wall_force_y = detail::force_y_on(s.contacts, m.constraints,
                                          static_cast<std::int32_t>(s.disks.size()) + 1, s.step.dt);

  // 7. integrate positions with the end-of-step velocities
  const double vmax = detail::update_positions(s);
  s.counters.drift += s.step.dt * (2.0 * vmax + std::abs(s.disks.solver[s.disks.size() + 1].vy));

  // 8. bonds: rupture, then creation
  rep.bonds_broken = detail::break_bonds(s, &m.constraints);
  if (s.kinetics.creation == BondCreation::Always) {
    rep.bonds_formed = detail::form_bonds(s, false);
  }

  ++s.counters.step;
  s.counters.time += s.step.dt;
  m.report = rep;
  return rep;
}

std::int64_t World::benchmark_sweeps(int sweeps) {
  Impl& m = *impl_;
  WorldState& s = m.s;
  if (!m.neighbours_valid) {
    detail::rebuild_contacts(s);
    m.neighbours_valid = true;
  }
  // Leaves the state as it was: velocities and impulses are restored (the
  // solver scratch is rebuilt by the next step anyway).
  const std::vector<SolverBody> saved = s.disks.solver;
  std::vector<std::array<double, 3>> saved_p(s.contacts.size());
  for (std::size_t k = 0; k < s.contacts.size(); ++k)
    for (int q = 0; q < 3; ++q) saved_p[k][q] = s.contacts[k].impulse[q];
  detail::free_velocities(s);
  detail::prepare(s, m.constraints);
  const detail::Passes passes(s, m.constraints, m.parts);
  passes.warm_start();
  for (int k = 0; k < sweeps; ++k) passes.sweep();
  const std::size_t n_active = detail::count_active(m.constraints);
  s.disks.solver = saved;
  for (std::size_t k = 0; k < s.contacts.size(); ++k)
    for (int q = 0; q < 3; ++q) s.contacts[k].impulse[q] = saved_p[k][q];
  return static_cast<std::int64_t>(sweeps) * static_cast<std::int64_t>(n_active);
}

void World::set_solve_observer(std::function<void(const SolveProgress&)> observer) {
  impl_->observer = std::move(observer);
}

std::size_t World::memory_bytes() const {
  const Impl& m = *impl_;
  const Disks& d = m.s.disks;
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return sizeof(Impl) + bytes(d.id) + bytes(d.x) + bytes(d.y) + bytes(d.theta) + bytes(d.r) +
         bytes(d.flags) + bytes(d.solver) + bytes(d.loads) + bytes(m.s.contacts) +
         bytes(m.constraints) + bytes(m.free_bodies) + m.solver.bytes() + bytes(m.parts.begin) + bytes(m.parts.inside) + bytes(m.parts.separator);
}

}  // namespace cemcd
