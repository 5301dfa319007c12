// What one series.csv row reports about a world: stress (paper Eqs. 12-13),
// p*, q* (Eq. 11), strains from the walls (Eq. 15), void ratio, contact and
// bond counts, solver figures. A quantity a case does not define is empty.
// Sign convention (soil mechanics): compression positive.
#pragma once

#include <cstdint>
#include <optional>

#include "cemcd/world.hpp"

namespace cemcd::cli {

// Sample strains from the top wall, w.r.t. its height at the case start:
// eps_xx = 0, eps_yy = -(y_wall - y_wall0) / y_wall0, gamma = x_wall / y_wall,
// eps_1,3 = (eps_xx + eps_yy)/2 +- sqrt(((eps_xx - eps_yy)/2)^2 + (gamma/2)^2)
// (Eq. 15), eps_p = eps_1 + eps_3, eps_q = eps_1 - eps_3. All dimensionless.
struct WallStrain {
  double gamma = 0.0;
  double eps_yy = 0.0;
  double eps_p = 0.0;
  double eps_q = 0.0;
};
WallStrain wall_strain(double y_wall_m, double y_wall0_m, double x_wall_m);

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
  std::optional<double> x_wall_m;  // top wall's cumulative horizontal shift; needs a top wall
  int n_contacts = 0;
  int n_bonded = 0;
  std::optional<double> kappa;         // bonded / contacts; empty without contacts
  double coordination = 0.0;
  int iterations = 0;                  // NLGS sweeps of the last step
  double residual_qm = 0.0, residual_max = 0.0;
  bool converged = true;
  double kinetic_energy_j_per_m = 0.0;
  std::int64_t bonds_formed = 0, bonds_broken = 0;  // since the world was built
};

// y_wall0_m: height of the top wall above the bottom wall at the case start
// (empty without two walls); stress_scale_pa: p*, q* scale (0: none).
Observation observe(const World& world, std::optional<double> y_wall0_m, double stress_scale_pa);

// Height of the top wall above the bottom wall, m; empty without two walls.
std::optional<double> wall_height(const World& world);

}  // namespace cemcd::cli
