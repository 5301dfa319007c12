// One time step, top to bottom: detect, prepare, warm start, solve, store,
// integrate, bonds.
#include <algorithm>
#include <cmath>

#include "bonds.hpp"
#include "detect.hpp"
#include "geometry.hpp"
#include "impl.hpp"
#include "integrate.hpp"
#include "nlgs.hpp"

namespace cemcd {

namespace {

// Average force of the disks on the top wall over the step, N/m (upward +).
double force_on_top_wall(const std::vector<detail::Constraint>& cs, std::int32_t top, double dt) {
  double fy = 0.0;
  for (const detail::Constraint& c : cs) {
    const double iy = c.p[0] * c.ny + c.p[1] * c.nx;  // y-impulse on b
    if (c.b == top) fy += iy;
    if (c.a == top) fy -= iy;
  }
  return fy / dt;
}

}  // namespace

StepReport World::step() {
  Impl& m = *impl_;
  WorldState& s = m.s;
  const SolverSettings& st = s.solver;
  StepReport rep;

  // 1. detect: rebuild the neighbour list once the disks may have moved by
  //    half the margin since the last rebuild.
  if (!m.neighbours_valid || s.counters.drift > 0.5 * detail::detection_margin(s)) {
    detail::rebuild_contacts(s);
    m.neighbours_valid = true;
  }

  // 2. free velocities, 3. prepare, 4. warm start
  detail::free_velocities(s);
  detail::prepare(s, m.constraints);
  detail::warm_start(m.constraints, s.disks.solver);

  // 5. solve: NLGS sweeps, convergence checked by a separate pass
  if (m.constraints.empty()) {
    rep.converged = true;
  }
  while (!rep.converged && rep.iterations < st.max_iter) {
    detail::sweep(m.constraints, s.disks.solver, st.relax);
    ++rep.iterations;
    if (rep.iterations == 1 || rep.iterations % st.check_every == 0 ||
        rep.iterations == st.max_iter) {
      const detail::Residual r = detail::check(m.constraints, s.disks.solver);
      rep.residual_qm = r.qm;
      rep.residual_max = r.max;
      rep.n_open = r.open;
      rep.n_stick = r.stick;
      rep.n_slide = r.slide;
      rep.n_roll = r.roll;
      rep.converged = r.qm <= st.tol && r.max <= st.tol_max;
    }
  }
  if (!rep.converged) ++s.counters.unconverged_steps;
  rep.n_constraints = static_cast<int>(m.constraints.size());

  // 6. store impulses (contacts outside the solve carry none)
  for (Contact& c : s.contacts) c.impulse[0] = c.impulse[1] = c.impulse[2] = 0.0;
  detail::store(m.constraints, s);
  m.top_wall_force_y = force_on_top_wall(
      m.constraints, static_cast<std::int32_t>(s.disks.size()) + 1, st.dt);

  // 7. integrate positions with the end-of-step velocities
  const double vmax = detail::update_positions(s);
  s.counters.drift += st.dt * (2.0 * vmax + std::abs(s.disks.solver[s.disks.size() + 1].vy));

  // 8. bonds: rupture, then creation
  rep.bonds_broken = detail::break_bonds(s);
  if (s.kinetics.creation == BondCreation::Always) {
    rep.bonds_formed = detail::form_bonds(s, false);
  }

  ++s.counters.step;
  s.counters.time += st.dt;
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
  const std::vector<SolverBody> saved = s.disks.solver;
  detail::free_velocities(s);
  detail::prepare(s, m.constraints);
  detail::warm_start(m.constraints, s.disks.solver);
  for (int k = 0; k < sweeps; ++k) detail::sweep(m.constraints, s.disks.solver, s.solver.relax);
  s.disks.solver = saved;
  return static_cast<std::int64_t>(sweeps) * static_cast<std::int64_t>(m.constraints.size());
}

std::size_t World::memory_bytes() const {
  const Impl& m = *impl_;
  const Disks& d = m.s.disks;
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return sizeof(Impl) + bytes(d.id) + bytes(d.x) + bytes(d.y) + bytes(d.theta) + bytes(d.r) +
         bytes(d.flags) + bytes(d.solver) + bytes(d.loads) + bytes(m.s.contacts) +
         bytes(m.constraints);
}

}  // namespace cemcd
