// Small builders for the physics tests.
#pragma once

#include <cmath>

#include "cemcd/measure.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/world.hpp"

namespace cemcd::test {

inline double disk_mass(double rho, double r) { return rho * M_PI * r * r; }

// A law without cohesion and without rolling resistance.
inline ContactLaw frictional(double mu_s) {
  ContactLaw law;
  law.h = 0.0;
  law.sigma_a = 0.0;
  law.mu_s = mu_s;
  law.mu_r = 0.0;
  return law;
}

inline WorldDef base_def() {
  WorldDef def;
  def.density = 2600.0;
  def.step.dt = 1e-4;
  def.solver.tol = 1e-12;
  def.solver.tol_max = 1e-11;
  def.solver.max_iter = 10000;
  def.solver.check_every = 1;
  def.kinetics.creation = BondCreation::Never;
  def.bonded_law = frictional(0.3);
  def.unbonded_law = frictional(0.3);
  return def;
}

inline DiskDef disk(double x, double y, double r) {
  DiskDef d;
  d.x = x;
  d.y = y;
  d.r = r;
  return d;
}

// The contact between ids i and j (j < 0: a wall) from World::contacts().
inline const ContactView* find_contact(const std::vector<ContactView>& cs, int i, int j) {
  for (const ContactView& c : cs) {
    if ((c.i == i && c.j == j) || (c.i == j && c.j == i)) return &c;
  }
  return nullptr;
}

// Runs a protocol stage to its end.
inline void run_stage(World& w, const StageSpec& spec, const ProtocolLaws& laws, ProtocolState& ps) {
  StageProgress p = begin_stage(w, spec, laws, ps);
  while (!advance_stage(w, spec, laws, p)) {
  }
}

}  // namespace cemcd::test
