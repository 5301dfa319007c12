#include "cemcd/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cemcd/measure.hpp"

namespace cemcd {

const char* stage_kind_name(StageKind k) {
  switch (k) {
    case StageKind::Aggregate: return "aggregate";
    case StageKind::Densify: return "densify";
    case StageKind::Confine: return "confine";
    case StageKind::Shear: return "shear";
  }
  return "?";
}

double default_step_fraction(StageKind k) {
  switch (k) {
    case StageKind::Aggregate: return 0.01;
    case StageKind::Densify: return 0.05;
    case StageKind::Confine: return 0.05;
    case StageKind::Shear: return 0.001;
  }
  return 0.01;
}

double rms_disk_speed(const World& world) {
  const WorldState& s = world.state();
  const Disks& d = s.disks;
  double mass = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (d.flags[k] & (kFixed | kOnBottomWall | kOnTopWall)) continue;
    mass += s.density * M_PI * d.r[k] * d.r[k];
  }
  return mass > 0.0 ? std::sqrt(2.0 * world.kinetic_energy() / mass) : 0.0;
}

namespace {

// The stages whose top wall can leave a torn sample behind.
bool is_test_wall_stage(StageKind k) { return k == StageKind::Confine || k == StageKind::Shear; }

// Whether the stage is bounded by kDefaultMaxSteps (it sets no max_time and is not a shear).
bool has_default_step_bound(const StageSpec& spec) {
  return !std::isfinite(spec.max_time) && spec.kind != StageKind::Shear;
}

}  // namespace

double stage_max_height_ratio(const StageSpec& spec) {
  if (std::isfinite(spec.max_height_ratio)) return spec.max_height_ratio;
  return is_test_wall_stage(spec.kind) && spec.sigma_star < 0.0 ? kDefaultTornHeightRatio
                                                                  : std::numeric_limits<double>::infinity();
}

double stage_max_time(const StageSpec& spec, const StageProgress& p) {
  return has_default_step_bound(spec) ? static_cast<double>(kDefaultMaxSteps) * p.dt : spec.max_time;
}

bool stage_torn(const World& world, const StageSpec& spec, const StageProgress& p) {
  return is_test_wall_stage(spec.kind) && *sample_height(world) > stage_max_height_ratio(spec) * p.height0;
}

double stage_gamma(const World& world, const StageProgress& p) {
  return (world.state().top.x_shift - p.x_shift0) / *sample_height(world);
}

namespace {

void require_box(const World& world) {
  const WorldState& s = world.state();
  if (!s.periodic || !s.bottom.present || !s.top.present)
    throw InputError("stage", "the protocol's stages need a periodic width and two walls");
}

}  // namespace

StageProgress begin_stage(World& world, const StageSpec& spec, const ProtocolLaws& laws,
                          ProtocolState& protocol) {
  require_box(world);
  const WorldState& s = world.state();
  StageProgress p;
  p.kind = spec.kind;
  p.time0 = world.time();
  p.height0 = *sample_height(world);  // require_box: both walls exist
  p.x_shift0 = s.top.x_shift;
  p.sigma_wall = spec.sigma_star * laws.stress_scale;
  const double rho = s.density;
  const double floor = spec.kind == StageKind::Shear ? 0.02 : 0.01;
  const double sigma_ref = std::max(std::abs(p.sigma_wall), floor * laws.stress_scale);
  p.v_ref = std::sqrt(sigma_ref / rho);

  BondKinetics kin = s.kinetics;
  switch (spec.kind) {
    case StageKind::Aggregate:
    case StageKind::Densify:
      // Construction: every contact cohesive (f_a = 3 l kPa), mu_r = 0, bonds form.
      world.set_laws(laws.construction, laws.construction);
      kin.creation = BondCreation::Always;
      world.set_kinetics(kin);
      world.set_gravity({0.0, 0.0});
      if (spec.kind == StageKind::Aggregate) {
        world.hold_top_wall();
        p.ke0 = world.kinetic_energy();
        // The reference speed of the aggregation is the initial one.
        double v2 = 0.0;
        for (const DiskView& d : world.disks()) v2 = std::max(v2, d.vx * d.vx + d.vy * d.vy);
        p.v_ref = std::sqrt(v2) > 0.0 ? std::sqrt(v2) : 0.01;
      } else {
        world.set_top_wall_stress(p.sigma_wall);
      }
      break;
    case StageKind::Confine:
    case StageKind::Shear:
      if (!protocol.test_started) {
        // Table I: every contact gets the initial parameters (all bonded);
        // broken bonds and new contacts get the residual ones, no new bond.
        world.set_laws(laws.initial, laws.residual);
        world.bond_close_pairs();
        kin.creation = BondCreation::Never;
        world.set_kinetics(kin);
        protocol.test_started = true;
      }
      world.set_top_wall_stress(p.sigma_wall);
      break;
  }
  if (spec.kind == StageKind::Shear) {
    p.attached = world.attach_disks_touching_walls();
    p.v_wall = spec.rate * p.v_ref;
    world.set_top_wall_velocity_x(p.v_wall);
    const auto disks = world.disks();
    p.x_start.resize(disks.size());
    p.y_start.resize(disks.size());
    // Unwrapped positions by id (the state keeps x unwrapped).
    for (std::size_t k = 0; k < s.disks.size(); ++k) {
      p.x_start[static_cast<std::size_t>(s.disks.id[k])] = s.disks.x[k];
      p.y_start[static_cast<std::size_t>(s.disks.id[k])] = s.disks.y[k];
    }
  } else {
    world.set_top_wall_velocity_x(0.0);
  }
  const double v_step = spec.kind == StageKind::Shear ? p.v_wall : p.v_ref;
  const double frac = spec.step_fraction > 0.0 ? spec.step_fraction : default_step_fraction(spec.kind);
  p.dt = spec.dt > 0.0 ? spec.dt : frac * laws.d_mean / v_step;
  Settings st = settings_of(s);
  st.step.dt = p.dt;
  // Construction re-bonds every contact anyway and its clusters move: the
  // creep correction would only cost sweeps there (about 10x, measured).
  if (!protocol.creep_saved) {
    protocol.creep_correction = st.bond.creep_correction;
    protocol.creep_saved = true;
  }
  const bool construction = spec.kind == StageKind::Aggregate || spec.kind == StageKind::Densify;
  st.bond.creep_correction = construction ? 0.0 : protocol.creep_correction;
  world.set_settings(st);
  return p;
}

bool advance_stage(World& world, const StageSpec& spec, const ProtocolLaws& laws,
                   StageProgress& p) {
  (void)laws;
  if (p.done) return true;
  world.step();
  ++p.steps;
  const WorldState& s = world.state();
  switch (spec.kind) {
    case StageKind::Aggregate:
      p.done = world.kinetic_energy() <= spec.ke_ratio * p.ke0;
      break;
    case StageKind::Densify:
    case StageKind::Confine: {
      const double vlim = spec.speed_tol * p.v_ref;
      const double target = p.sigma_wall * s.width;
      const double sigma_ref = p.v_ref * p.v_ref * s.density;
      const bool calm = rms_disk_speed(world) <= vlim && std::abs(world.top_wall_vy()) <= vlim &&
                        std::abs(world.top_wall_force_y() - target) <= spec.force_tol * sigma_ref * s.width;
      p.calm_steps = calm ? p.calm_steps + 1 : 0;
      p.done = p.calm_steps >= spec.window_steps;
      break;
    }
    case StageKind::Shear:
      p.done = stage_gamma(world, p) >= spec.gamma_max;
      break;
  }
  if (!p.done && stage_torn(world, spec, p)) p.done = true;  // summary.json: torn, criterion not met
  // The default bound counts steps: a sum of dt would reach it a step early or late.
  const bool past_default = has_default_step_bound(spec) && p.steps >= kDefaultMaxSteps;
  if (!p.done && (world.time() - p.time0 >= spec.max_time || past_default)) {
    p.done = true;
    p.timed_out = true;
  }
  return p.done;
}

}  // namespace cemcd
