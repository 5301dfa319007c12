#include "cemcd/observe.hpp"

#include <cmath>

#include "cemcd/measure.hpp"

namespace cemcd {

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

Observation observe(const World& world, const ObserveRef& ref, const LastStep& last) {
  const WorldState& s = world.state();
  Observation o;
  o.step = world.step_index();
  o.time_s = world.time();

  if (const std::optional<SampleStress> st = sample_stress(world, ref.stress_scale_pa)) {
    o.sxx_pa = st->sigma.xx;
    o.syy_pa = st->sigma.yy;
    o.sxy_pa = st->sigma.xy;
    o.syx_pa = st->sigma.yx;
    o.void_ratio = st->void_ratio;
    o.p_star = st->p_star;
    o.q_star = st->q_star;
  }
  if (const std::optional<TopWallReading> w =
          read_top_wall(world, ref.x_shift0_m, ref.y_wall0_m, ref.stress_scale_pa, ref.d_mean_m)) {
    o.x_wall_m = w->x_wall_m;
    o.v_wall_m_s = w->v_wall_m_s;
    o.wall_force_y = last.wall_force_y;
    o.sigma_star = w->sigma_star;
    o.inertia_number = w->inertia_number;
    o.y_wall_m = w->y_wall_m;
    if (w->strain) {
      o.gamma = w->strain->gamma;
      o.eps_p = w->strain->eps_p;
      o.eps_q = w->strain->eps_q;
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

}  // namespace cemcd
