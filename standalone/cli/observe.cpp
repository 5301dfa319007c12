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

std::optional<double> wall_sigma(const World& world) {
  const WorldState& s = world.state();
  if (!s.top.present || s.top.mode != WallMode::Stress) return std::nullopt;
  return s.top.sigma;
}

LastStep last_step_of(const World& world) {
  const StepReport& r = world.last_report();
  LastStep l;
  l.iterations = r.iterations;
  l.residual_qm = r.residual_qm;
  l.residual_max = r.residual_max;
  l.converged = r.converged;
  l.wall_force_y = world.top_wall_force_y();
  return l;
}

std::optional<double> inertia_number(double v_wall, double height, double d_mean, double sigma, double rho) {
  if (sigma == 0.0 || !(height > 0.0) || !(rho > 0.0)) return std::nullopt;
  return std::abs(v_wall) / height * d_mean / std::sqrt(std::abs(sigma) / rho);
}

Observation observe(const World& world, const ObserveRef& ref, const LastStep& last) {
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
    if (ref.stress_scale_pa > 0.0) {
      const Principal pr = principal(sigma);
      o.p_star = p_star(pr, ref.stress_scale_pa);
      o.q_star = q_star(pr, ref.stress_scale_pa);
    }
  }
  const std::optional<double> height = wall_height(world);
  if (s.top.present) {
    const double x_wall = s.top.x_shift - ref.x_shift0_m;
    o.x_wall_m = x_wall;
    const double v_wall = s.disks.solver[s.disks.size() + 1].vx;
    o.v_wall_m_s = v_wall;
    o.wall_force_y = last.wall_force_y;
    if (const std::optional<double> sigma = wall_sigma(world)) {
      if (ref.stress_scale_pa > 0.0) o.sigma_star = *sigma / ref.stress_scale_pa;
      if (height) o.inertia_number = inertia_number(v_wall, *height, ref.d_mean_m, *sigma, s.density);
    }
    if (height && ref.y_wall0_m) {
      const WallStrain e = wall_strain(*height, *ref.y_wall0_m, x_wall);
      o.y_wall_m = *height;
      o.gamma = e.gamma;
      o.eps_p = e.eps_p;
      o.eps_q = e.eps_q;
    }
  }

  const ContactCounts counts = count_contacts(world);
  o.n_contacts = counts.contacts;
  o.n_bonded = counts.bonded;
  if (counts.contacts > 0) o.kappa = counts.kappa;
  o.coordination = counts.coordination;

  o.iterations = last.iterations;
  o.residual_qm = last.residual_qm;
  o.residual_max = last.residual_max;
  o.converged = last.converged || o.step == 0;
  o.kinetic_energy_j_per_m = world.kinetic_energy();
  o.bonds_formed = s.counters.bonds_formed;
  o.bonds_broken = s.counters.bonds_broken;
  return o;
}

void set_band(Observation& o, const World& world, const ObserveRef& ref, double thickness_m, double void_ratio,
              double kappa) {
  o.band_thickness_d = ref.d_mean_m > 0.0 ? std::optional<double>(thickness_m / ref.d_mean_m) : std::nullopt;
  o.band_void_ratio = void_ratio;
  o.band_kappa = kappa;
  if (const std::optional<double> sigma = wall_sigma(world); sigma && o.v_wall_m_s)
    o.inertia_number = inertia_number(*o.v_wall_m_s, thickness_m, ref.d_mean_m, *sigma, world.state().density);
}

}  // namespace cemcd::cli
