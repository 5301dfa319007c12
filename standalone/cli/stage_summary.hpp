// The summary.json entry of a finished stage, as JSON text (the run keeps it
// in its bookkeeping, so a checkpoint holds it and a resumed run writes the
// same summary). Every value is {"value": ..., "unit": ...} with its unit or
// "dimensionless"; kind, index, flags and notes are plain.
//  - every stage: index, kind, steps, end_step, end_time, time (simulated
//    time of the stage), dt, and the final void_ratio, p_star, q_star, kappa,
//    coordination, n_contacts, n_bonded, y_wall; the stage's bond ruptures by
//    cause (bond_breaks: tension, sliding, rolling, mixed, stuck, total; see
//    cemcd::BreakCause and detail::rupture_cause);
//  - protocol stages: the contact fabric at the end (fabric: contact_fabric's
//    sectors, anisotropy and direction, bonded, unbonded and all);
//  - protocol stages: sigma_star, sigma_wall, v_ref, timed_out, criterion_met;
//    aggregate: the kinetic energy at the start and end and their ratio;
//    densify, confine: the equilibrium figures (rms disk speed / v_ref, wall
//    speed / v_ref, wall force mismatch / (sigma_ref width), calm steps);
//  - shear: the yield point (peak of q* vs eps_q: q*, p*, eps_q, eps_p, gamma
//    at the peak), the plastic increment there (d_eps_p, d_eps_q) and the
//    dilatancy angle psi (degrees, dilation positive), from find_yield on the
//    stage's rows; the steady state (mean q*, p*, q*/p* over gamma >= 0.6
//    gamma_max); the shear band at the end (H/<d>, its slab, void ratio and
//    kappa inside, with the rule in "band_note"); the inertia number; v_wall;
//    the fabric when the stage began (fabric_start); the stage's ruptures
//    inside the final band and outside it (bond_breaks_in_band,
//    bond_breaks_outside_band), each placed by its height in the sample at
//    the rupture; the largest q* of the stage apart from the yield point
//    (max_q_star, max_eps_q, max_gamma).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "case_def.hpp"
#include "cemcd/analysis.hpp"
#include "cemcd/world.hpp"
#include "cemcd/observe.hpp"
#include "run_book.hpp"

namespace cemcd::cli {

// What every stage reports; `final_state` is observed at the stage's end.
struct StageEnd {
  std::size_t index = 0;
  const StageDef* stage = nullptr;
  std::int64_t steps = 0;
  double time0_s = 0.0;  // world time at the stage start
  Observation final_state;
  BreakTally breaks;     // the stage's bond ruptures by cause
};

// The contact fabric of the world now (cemcd::contact_fabric), as the JSON
// text of a summary.json "fabric" entry.
std::string fabric_record(const World& world);

std::string steps_stage_record(const World& world, const StageEnd& end);

// aggregate, densify, confine.
std::string protocol_stage_record(const World& world, const StageEnd& end, const CaseDef& def,
                                  const StageProgress& progress);

// The shear band at the end of a shear stage.
struct ShearEnd {
  Band band;
  SlabStats band_stats;
  double layer_height_m = 0.0;
  const std::vector<ShearSample>* history = nullptr;
  const std::vector<ShearBreak>* breaks = nullptr;  // the stage's ruptures, with their heights
  const std::string* start_fabric = nullptr;       // fabric_record() when the stage began
};
std::string shear_stage_record(const World& world, const StageEnd& end, const CaseDef& def,
                               const StageProgress& progress, const ShearEnd& shear);

// The equilibrium figures of densify / confine (docs/model.md, "The protocol": the criterion), as
// cemcd::advance_stage tests them.
struct Equilibrium {
  double rms_speed_ratio = 0.0;   // mass-weighted rms speed of the free disks / v_ref
  double wall_speed_ratio = 0.0;  // |vertical speed of the top wall| / v_ref
  double force_ratio = 0.0;       // |force on the wall - sigma_wall width| / (sigma_ref width)
};
Equilibrium equilibrium_figures(const World& world, const StageProgress& progress, double wall_force_y);

}  // namespace cemcd::cli
