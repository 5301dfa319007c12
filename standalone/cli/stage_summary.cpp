#include "stage_summary.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "cemcd/protocol.hpp"
#include "json_quantity.hpp"

namespace cemcd::cli {
namespace {

using nlohmann::ordered_json;

ordered_json quantity_if(bool defined, double value, const char* unit) {
  return quantity(defined ? std::optional<double>(value) : std::nullopt, unit);
}

const char* const kBandNote =
    "H = (y_90 - y_10) / 0.8, with y_10 and y_90 the heights where the profile of the mean horizontal "
    "displacement since the shear start, <x>(y) / x_wall, by layers of height layer_height (profile.csv), "
    "first reaches 0.1 and 0.9 (linear between layer centres, 0 at the bottom wall, 1 at the top); the band "
    "is the slab of height H centred on (y_10 + y_90) / 2, clipped to the sample; a homogeneous shear gives "
    "H = the sample height";

const char* const kCauseNames[kBreakCauses] = {"tension", "sliding", "rolling", "mixed", "stuck"};

ordered_json breaks_json(const BreakTally& b) {
  ordered_json j;
  for (int c = 0; c < kBreakCauses; ++c) j[kCauseNames[c]] = quantity(b.by_cause[c], "dimensionless");
  j["total"] = quantity(b.total(), "dimensionless");
  return j;
}

const char* const kBreaksNote =
    "bonds that left Omega in the stage, by what they did in that step (their impulses against the thresholds, "
    "relative 1e-9): tension = open at the tensile threshold f_a; sliding = at the Coulomb bound; rolling = at "
    "the rolling bound (with mu_r = 0 rolling is free: a bond below the tensile and sliding bounds); mixed = "
    "sliding and rolling; stuck = below every threshold (the creep the solve's tolerance leaves, or both sides "
    "driven)";

ordered_json fabric_part(const FabricPart& f) {
  ordered_json j;
  j["n"] = quantity(f.n, "dimensionless");
  j["counts"] = quantity(f.counts, "dimensionless");
  j["anisotropy"] = quantity(f.anisotropy, "dimensionless");
  j["direction"] = quantity(f.direction_deg, "degrees");
  return j;
}

ordered_json common(const World& world, const StageEnd& e) {
  const Observation& f = e.final_state;
  ordered_json j;
  j["index"] = e.index;
  j["kind"] = e.stage->kind;
  j["steps"] = quantity(e.steps, "dimensionless");
  j["end_step"] = quantity(world.step_index(), "dimensionless");
  j["end_time"] = quantity(world.time(), "s");
  j["time"] = quantity(world.time() - e.time0_s, "s");
  j["dt"] = quantity(world.state().step.dt, "s");
  j["void_ratio"] = quantity(f.void_ratio, "dimensionless");
  j["p_star"] = quantity(f.p_star, "dimensionless");
  j["q_star"] = quantity(f.q_star, "dimensionless");
  j["kappa"] = quantity(f.kappa, "dimensionless");
  j["coordination"] = quantity(f.coordination, "dimensionless");
  j["n_contacts"] = quantity(f.n_contacts, "dimensionless");
  j["n_bonded"] = quantity(f.n_bonded, "dimensionless");
  j["y_wall"] = quantity(f.y_wall_m, "m");
  j["bond_breaks"] = breaks_json(e.breaks);
  j["bond_breaks_note"] = kBreaksNote;
  return j;
}

void protocol_common(ordered_json& j, const World& world, const StageEnd& e, const CaseDef& def,
                     const StageProgress& p) {
  j["sigma_star"] = quantity(e.stage->spec.sigma_star, "dimensionless");
  j["sigma_wall"] = quantity(p.sigma_wall, "Pa");
  j["v_ref"] = quantity(p.v_ref, "m/s");
  j["stress_scale"] = quantity(def.stress_scale_pa, "Pa");
  const bool torn = stage_torn(world, e.stage->spec, p);
  j["timed_out"] = p.timed_out;
  const double max_height_ratio = stage_max_height_ratio(e.stage->spec);
  if (std::isfinite(max_height_ratio)) {  // only where a bound is in force: other summaries keep their bytes
    j["torn"] = torn;
    j["max_height_ratio"] = quantity(max_height_ratio, "dimensionless");
  }
  j["criterion_met"] = p.done && !p.timed_out && !torn;
  const double max_time = stage_max_time(e.stage->spec, p);
  j["max_time"] = quantity_if(std::isfinite(max_time), max_time, "s");
}

}  // namespace

Equilibrium equilibrium_figures(const World& world, const StageProgress& p, double wall_force_y) {
  const WorldState& s = world.state();
  const double rms = rms_disk_speed(world);
  const double sigma_ref = p.v_ref * p.v_ref * s.density;
  Equilibrium e;
  e.rms_speed_ratio = rms / p.v_ref;
  e.wall_speed_ratio = std::abs(world.top_wall_vy()) / p.v_ref;
  e.force_ratio = std::abs(wall_force_y - p.sigma_wall * s.width) / (sigma_ref * s.width);
  return e;
}

std::string fabric_record(const World& world) {
  const Fabric f = contact_fabric(world);
  ordered_json j;
  j["sectors"] = quantity(f.sectors, "dimensionless");
  j["sector_width"] = quantity(180.0 / f.sectors, "degrees");
  j["bonded"] = fabric_part(f.bonded);
  j["unbonded"] = fabric_part(f.unbonded);
  j["all"] = fabric_part(f.all);
  j["note"] =
      "disk-disk contacts (World::contacts()) by the orientation of their normal, folded into [0, 180) degrees "
      "from the x axis, counted per sector k = [k, k + 1) sector_width; anisotropy a = 2 (F_1 - F_2) of "
      "F = <n n^T> (distribution ~ (1 + a cos 2(theta - direction)) / pi)";
  return j.dump();
}

std::string steps_stage_record(const World& world, const StageEnd& end) { return common(world, end).dump(); }

std::string protocol_stage_record(const World& world, const StageEnd& end, const CaseDef& def,
                                  const StageProgress& p) {
  ordered_json j = common(world, end);
  protocol_common(j, world, end, def, p);
  const StageSpec& spec = end.stage->spec;
  if (p.kind == StageKind::Aggregate) {
    const double ke = world.kinetic_energy();
    j["kinetic_energy_start"] = quantity(p.ke0, "J/m");
    j["kinetic_energy"] = quantity(ke, "J/m");
    j["kinetic_energy_ratio"] = quantity_if(p.ke0 > 0.0, ke / p.ke0, "dimensionless");
    j["ke_ratio"] = quantity(spec.ke_ratio, "dimensionless");
  } else {
    const Equilibrium e = equilibrium_figures(world, p, end.final_state.wall_force_y.value_or(0.0));
    ordered_json eq;
    eq["rms_speed_ratio"] = quantity(e.rms_speed_ratio, "dimensionless");
    eq["wall_speed_ratio"] = quantity(e.wall_speed_ratio, "dimensionless");
    eq["force_ratio"] = quantity(e.force_ratio, "dimensionless");
    eq["calm_steps"] = quantity(p.calm_steps, "dimensionless");
    eq["speed_tol"] = quantity(spec.speed_tol, "dimensionless");
    eq["force_tol"] = quantity(spec.force_tol, "dimensionless");
    eq["window_steps"] = quantity(spec.window_steps, "dimensionless");
    j["equilibrium"] = std::move(eq);
    j["eps_p"] = quantity(end.final_state.eps_p, "dimensionless");
  }
  j["fabric"] = ordered_json::parse(fabric_record(world));
  return j.dump();
}

std::string shear_stage_record(const World& world, const StageEnd& end, const CaseDef& def,
                               const StageProgress& p, const ShearEnd& shear) {
  ordered_json j = common(world, end);
  protocol_common(j, world, end, def, p);
  const StageSpec& spec = end.stage->spec;
  const Observation& f = end.final_state;
  j["gamma"] = quantity(f.gamma, "dimensionless");
  j["gamma_max"] = quantity(spec.gamma_max, "dimensionless");
  j["eps_p"] = quantity(f.eps_p, "dimensionless");
  j["eps_q"] = quantity(f.eps_q, "dimensionless");
  j["v_wall"] = quantity(p.v_wall, "m/s");
  j["attached_disks"] = quantity(p.attached, "dimensionless");

  const std::vector<ShearSample>& h = *shear.history;
  const YieldPoint y = find_yield(h);
  j["peak_q_star"] = quantity_if(y.found, y.q_star, "dimensionless");
  j["peak_p_star"] = quantity_if(y.found, y.p_star, "dimensionless");
  j["peak_eps_q"] = quantity_if(y.found, y.eps_q, "dimensionless");
  j["peak_eps_p"] = quantity_if(y.found, y.eps_p, "dimensionless");
  j["peak_gamma"] = quantity_if(y.found, y.gamma, "dimensionless");
  j["d_eps_p"] = quantity_if(y.found, y.d_eps_p, "dimensionless");
  j["d_eps_q"] = quantity_if(y.found, y.d_eps_q, "dimensionless");
  j["dilatancy_angle"] = quantity_if(y.found && y.d_eps_q != 0.0, y.psi_deg, "degrees");
  j["max_q_star"] = quantity_if(y.found, y.max_q_star, "dimensionless");
  j["max_eps_q"] = quantity_if(y.found, y.max_eps_q, "dimensionless");
  j["max_gamma"] = quantity_if(y.found, y.max_gamma, "dimensionless");
  j["yield_note"] =
      "yield = the first (rigid) peak of q* against eps_q over the stage's series rows: the first row whose q* is "
      "at least every earlier row's and is not exceeded within the next 0.005 of eps_q (max_q_star: the largest "
      "q* of the stage); (d_eps_p, d_eps_q) over [peak, peak + 0.005 of eps_q]; psi = asin(-d_eps_p / d_eps_q) "
      "(compression positive, so psi > 0 is dilation)";

  const double gamma_from = 0.6 * spec.gamma_max;
  const SteadyState ss = steady_state(h, gamma_from);
  j["steady_gamma_from"] = quantity(gamma_from, "dimensionless");
  j["steady_samples"] = quantity(ss.samples, "dimensionless");
  j["steady_q_star"] = quantity_if(ss.found, ss.q_star, "dimensionless");
  j["steady_p_star"] = quantity_if(ss.found, ss.p_star, "dimensionless");
  j["steady_ratio"] = quantity_if(ss.found, ss.ratio, "dimensionless");
  j["steady_q_star_std"] = quantity_if(ss.found, ss.q_star_std, "dimensionless");

  const Band& b = shear.band;
  const double d = def.laws.d_mean;
  j["band_thickness_d"] = quantity_if(b.valid, b.thickness / d, "dimensionless");
  j["band_thickness"] = quantity_if(b.valid, b.thickness, "m");
  j["band_y_lo"] = quantity_if(b.valid, b.y_lo, "m");
  j["band_y_hi"] = quantity_if(b.valid, b.y_hi, "m");
  j["band_void_ratio"] = quantity_if(b.valid, shear.band_stats.void_ratio, "dimensionless");
  j["band_kappa"] = quantity_if(b.valid, shear.band_stats.kappa, "dimensionless");
  j["layer_height"] = quantity(shear.layer_height_m, "m");
  j["band_note"] = kBandNote;
  const double height = f.y_wall_m.value_or(0.0);
  j["inertia_number"] = quantity(
      inertia_number(p.v_wall, b.valid ? b.thickness : height, d, p.sigma_wall, world.state().density),
      "dimensionless");
  j["inertia_note"] = "I = v_wall / H * <d> / sqrt(|sigma_wall| / rho), H the final band thickness";

  // The ruptures inside the final band, placed by their height in the sample then.
  BreakTally in_band, outside;
  if (shear.breaks) {
    const double y0 = world.state().bottom.y, height = world.state().top.y - y0;
    const double lo = height > 0.0 ? (b.y_lo - y0) / height : 0.0, hi = height > 0.0 ? (b.y_hi - y0) / height : 0.0;
    for (const ShearBreak& r : *shear.breaks) {
      const bool inside = b.valid && r.height >= lo && r.height <= hi;
      ++(inside ? in_band : outside).by_cause[r.cause];
    }
  }
  j["bond_breaks_in_band"] = breaks_json(in_band);
  j["bond_breaks_outside_band"] = breaks_json(outside);
  j["bond_breaks_band_note"] =
      "the stage's ruptures inside the final band and outside it: each placed by its contact point's height as a "
      "fraction of the sample's height at the rupture, (y - y_bottom) / (y_top - y_bottom), against the band's "
      "slab [band_y_lo, band_y_hi] as a fraction of the height at the end";
  if (shear.start_fabric && !shear.start_fabric->empty())
    j["fabric_start"] = ordered_json::parse(*shear.start_fabric);
  j["fabric"] = ordered_json::parse(fabric_record(world));
  return j.dump();
}

}  // namespace cemcd::cli
