// Stage kind "shear": the top wall moves at v_wall under sigma_wall, the disks
// touching a wall move with it (cemcd::begin_stage), up to gamma_max.
// Rows: every step while gamma is below [output] every_step_to_gamma, then
// whenever gamma (from the stage start) passes the next multiple of 0.005,
// or every [output] every steps; profiles at every 0.1 of gamma; both at the
// end. Each row carries the shear band of the present profile.
#include <cmath>

#include "cemcd/analysis.hpp"
#include "cemcd/protocol.hpp"
#include "stage_summary.hpp"
#include "stages.hpp"

namespace cemcd::cli {
namespace {

// The profile of the present state and its band.
struct Snapshot {
  std::vector<Layer> layers;
  double x_wall = 0.0;  // top wall's displacement since the shear start, m
  Band band;
  SlabStats band_stats;
};

Snapshot snapshot(const World& world, const StageProgress& p, double layer_height) {
  Snapshot s;
  s.layers = layer_profile(world, p, layer_height);
  s.x_wall = world.state().top.x_shift - p.x_shift0;
  s.band = find_band(s.layers, s.x_wall);
  if (s.band.valid) s.band_stats = slab_stats(s.layers, s.band.y_lo, s.band.y_hi);
  return s;
}

void row(StageContext& ctx, const Snapshot& snap) {
  Observation o = ctx.observe();
  if (snap.band.valid)
    set_band(o, ctx.world(), ctx.observe_ref(), snap.band.thickness, snap.band_stats.void_ratio,
             snap.band_stats.kappa);
  ctx.record(o);
  ctx.book().history.push_back({o.gamma.value_or(0.0), o.eps_p.value_or(0.0), o.eps_q.value_or(0.0),
                                o.p_star.value_or(0.0), o.q_star.value_or(0.0)});
}

}  // namespace

void run_shear_stage(StageContext& ctx, const StageDef& stage) {
  World& world = ctx.world();
  RunBook& book = ctx.book();
  const CaseDef& def = ctx.case_def();
  const ProtocolLaws& laws = def.laws;
  if (!book.stage_begun) {
    book.progress = begin_stage(world, stage.spec, laws, book.protocol);
    book.next_row_k = 1;
    book.next_profile_k = 1;
    book.history.clear();
    ctx.mark_begun();
    book.shear_start_fabric = fabric_record(world);
  }
  const StageProgress& p = book.progress;
  const double layer_height = def.output.layer_height_m.value_or(laws.d_mean);
  const std::optional<std::int64_t> every = def.output.every_steps;
  const double every_step_to_gamma = def.output.every_step_to_gamma;
  while (!p.done) {
    const bool done = advance_stage(world, stage.spec, laws, book.progress);
    const double gamma = stage_gamma(world, p);
    ctx.after_step(gamma, stage.spec.gamma_max);
    if (done) break;
    const bool is_row = gamma < every_step_to_gamma ||
                        (every ? p.steps % *every == 0
                               : gamma >= static_cast<double>(book.next_row_k) * kShearRowGamma);
    const bool is_profile = gamma >= static_cast<double>(book.next_profile_k) * kProfileGamma;
    if (is_row || is_profile) {
      const Snapshot snap = snapshot(world, p, layer_height);
      if (is_profile) {
        ctx.write_profile(snap.layers, gamma, snap.x_wall);
        while (static_cast<double>(book.next_profile_k) * kProfileGamma <= gamma) ++book.next_profile_k;
      }
      if (is_row) {
        row(ctx, snap);
        while (static_cast<double>(book.next_row_k) * kShearRowGamma <= gamma) ++book.next_row_k;
      }
    }
    ctx.between_steps();
  }
  // The stage's end: a row, a profile, the summary entry.
  const double gamma = stage_gamma(world, p);
  const Snapshot snap = snapshot(world, p, layer_height);
  ctx.write_profile(snap.layers, gamma, snap.x_wall);
  row(ctx, snap);
  Observation end = ctx.observe();
  const StageEnd e{ctx.stage_index(), &stage, ctx.stage_steps_done(), book.stage_time0_s, end, book.stage_breaks};
  const ShearEnd shear{snap.band, snap.band_stats, layer_height, &book.history, &book.shear_breaks,
                       &book.shear_start_fabric};
  ctx.finish_stage(shear_stage_record(world, e, def, p, shear));
}

}  // namespace cemcd::cli
