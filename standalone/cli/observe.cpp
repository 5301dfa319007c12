#include "observe.hpp"

#include <cmath>

#include "cemcd/measure.hpp"

namespace cemcd::cli {

WallStrain wall_strain(double y_wall_m, double y_wall0_m, double x_wall_m) {
  WallStrain e;
  const double eps_xx = 0.0;
  e.eps_yy = -(y_wall_m - y_wall0_m) / y_wall0_m;
  e.gamma = x_wall_m / y_wall_m;
  const double centre = 0.5 * (eps_xx + e.eps_yy);
  const double radius = std::hypot(0.5 * (eps_xx - e.eps_yy), 0.5 * e.gamma);
  const double eps_1 = centre + radius;
  const double eps_3 = centre - radius;
  e.eps_p = eps_1 + eps_3;
  e.eps_q = eps_1 - eps_3;
  return e;
}

std::optional<double> wall_height(const World& world) {
  const WorldState& s = world.state();
  if (!s.bottom.present || !s.top.present) return std::nullopt;
  return s.top.y - s.bottom.y;
}

Observation observe(const World& world, std::optional<double> y_wall0_m, double stress_scale_pa) {
  const WorldState& s = world.state();
  Observation o;
  o.step = world.step_index();
  o.time_s = world.time();

  if (const std::optional<double> volume = sample_volume(world)) {
    const Stress2 sigma = stress_tensor(world, *volume);
    o.sxx_pa = sigma.xx;
    o.syy_pa = sigma.yy;
    o.sxy_pa = sigma.xy;
    o.syx_pa = sigma.yx;
    o.void_ratio = void_ratio(*volume, solid_area(world));
    if (stress_scale_pa > 0.0) {
      const Principal pr = principal(sigma);
      o.p_star = p_star(pr, stress_scale_pa);
      o.q_star = q_star(pr, stress_scale_pa);
    }
  }
  if (s.top.present) o.x_wall_m = s.top.x_shift;
  if (const std::optional<double> height = wall_height(world); height && y_wall0_m) {
    const WallStrain e = wall_strain(*height, *y_wall0_m, s.top.x_shift);
    o.y_wall_m = *height;
    o.gamma = e.gamma;
    o.eps_p = e.eps_p;
    o.eps_q = e.eps_q;
  }

  const ContactCounts counts = count_contacts(world);
  o.n_contacts = counts.contacts;
  o.n_bonded = counts.bonded;
  if (counts.contacts > 0) o.kappa = counts.kappa;
  o.coordination = counts.coordination;

  const StepReport& last = world.last_report();
  o.iterations = last.iterations;
  o.residual_qm = last.residual_qm;
  o.residual_max = last.residual_max;
  o.converged = last.converged || o.step == 0;
  o.kinetic_energy_j_per_m = world.kinetic_energy();
  o.bonds_formed = s.counters.bonds_formed;
  o.bonds_broken = s.counters.bonds_broken;
  return o;
}

}  // namespace cemcd::cli
