// What one series.csv row reports about a world: stress (paper Eqs. 12-13),
// p*, q* (Eq. 11), strains from the walls (Eq. 15), void ratio, contact and
// bond counts, solver figures, the top wall's control and the inertia
// number. A quantity a case does not define is empty.
// Sign convention (soil mechanics): compression positive.
#pragma once

#include <cstdint>
#include <optional>

#include "cemcd/measure.hpp"
#include "cemcd/world.hpp"

namespace cemcd {

// The strains, wall height and stress and the inertia number of a row:
// cemcd/measure.hpp (read_top_wall).

// The reference of the strains and the scales of a row.
struct ObserveRef {
  // Height of the top wall above the bottom wall at the reference (the case
  // start for "steps" stages, the stage start for protocol stages), m;
  // empty without two walls.
  std::optional<double> y_wall0_m;
  double x_shift0_m = 0.0;       // top wall's x shift at the reference, m
  double stress_scale_pa = 0.0;  // p*, q*, sigma* scale (0: none)
  double d_mean_m = 0.0;         // <d>, m (inertia number)
};

// Figures of the last time step that the world does not keep in its state
// (the run keeps them, so that a resumed run reports the same).
struct LastStep {
  std::int32_t iterations = 0;
  double residual_qm = 0.0, residual_max = 0.0;
  bool converged = true;
  double wall_force_y = 0.0;  // N/m, force of the disks on the top wall (upward +)
};
LastStep last_step_of(const World& world);

struct Observation {
  std::int64_t step = 0;
  double time_s = 0.0;
  // Need a sample volume (two walls and a periodic width):
  std::optional<double> sxx_pa, syy_pa, sxy_pa, syx_pa;  // sxy: force along x on planes normal to y
  std::optional<double> void_ratio;
  // Need the volume and a stress scale > 0:
  std::optional<double> p_star, q_star;
  // Need two walls (y_wall: height of the top wall above the bottom wall):
  std::optional<double> gamma, eps_p, eps_q, y_wall_m;
  std::optional<double> x_wall_m;  // top wall's horizontal displacement since the reference; needs a top wall
  int n_contacts = 0;
  int n_bonded = 0;
  std::optional<double> kappa;         // bonded / contacts; empty without contacts
  double coordination = 0.0;
  int iterations = 0;                  // NLGS sweeps of the last step
  double residual_qm = 0.0, residual_max = 0.0;
  bool converged = true;
  double kinetic_energy_j_per_m = 0.0;
  std::int64_t bonds_formed = 0, bonds_broken = 0;  // since the world was built
  // The top wall (empty without one):
  std::optional<double> sigma_star;    // imposed stress / scale, while stress-controlled
  std::optional<double> v_wall_m_s;    // horizontal velocity
  std::optional<double> wall_force_y;  // N/m, of the disks on the wall (upward +), last step
  // I = v_wall / H * <d> / sqrt(|sigma_wall| / rho), H the band thickness
  // when known (set_band), else the sample height; empty when sigma_wall = 0.
  std::optional<double> inertia_number;
  // The shear band (set_band; shear stages): H / <d>, void ratio and kappa inside.
  std::optional<double> band_thickness_d, band_void_ratio, band_kappa;
};

Observation observe(const World& world, const ObserveRef& ref, const LastStep& last);

// Adds the band figures to a row and takes its thickness for the inertia number.
void set_band(Observation& o, const World& world, const ObserveRef& ref, double thickness_m, double void_ratio,
              double kappa);

}  // namespace cemcd
