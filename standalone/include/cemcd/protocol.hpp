// The paper's protocol as stages (docs/model.md, "The protocol"): aggregation and
// densification build a sample; confinement and shear test it. A stage is
// begun once, then advanced one time step at a time until it reports done;
// its progress is plain data (a checkpoint saves it with the world).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "cemcd/world.hpp"

namespace cemcd {

// The contact parameters of the protocol (paper Table I and Sec. III A).
struct ProtocolLaws {
  ContactLaw construction{0.1, 30e3, 0.3, 0.0};  // all contacts during construction
  ContactLaw initial{0.1, 30e3, 0.3, 0.0167};    // every contact at the start of the shear test
  ContactLaw residual{0.0, 0.0, 0.3, 0.0};       // broken bonds and new contacts during the test
  double stress_scale = 3000.0;  // h sigma_a of the initial law, Pa: normalizes sigma*, p*, q*
  double d_mean = 0.01;          // mean diameter <d>, m (time-step rule, inertia number)
};

enum class StageKind : std::uint8_t { Aggregate, Densify, Confine, Shear };
const char* stage_kind_name(StageKind k);

struct StageSpec {
  StageKind kind = StageKind::Aggregate;
  double sigma_star = 0.0;   // sigma_wall / stress_scale (densify, confine, shear), dimensionless
  double gamma_max = 2.5;    // shear: stop at this shear strain, dimensionless
  // s of simulated time; then stop, flagged timed_out. Unset (infinite):
  // aggregate, densify and confine stop after kDefaultMaxSteps steps instead
  // (a criterion that is never met must not run for ever); shear has no bound.
  double max_time = std::numeric_limits<double>::infinity();
  double dt = 0.0;           // s; 0: the stage's rule (step_fraction <d> / v_ref)
  double step_fraction = 0.0;  // displacement per step at v_ref / <d>; 0: the kind's default
  // Aggregate: at rest once the kinetic energy is below ke_ratio times its
  // value at the stage start.
  double ke_ratio = 1e-3;    // dimensionless
  // Densify / confine: equilibrium once, for window_steps consecutive steps,
  // the disks (mass-weighted rms speed) and the wall move slower than
  // speed_tol v_ref and the force
  // of the disks on the wall matches sigma_wall * width within force_tol,
  // with v_ref = sqrt(sigma_ref / rho), sigma_ref = max(|sigma_wall|, 0.01 scale).
  double speed_tol = 1e-3;   // dimensionless
  double force_tol = 1e-2;   // dimensionless
  int window_steps = 50;
  // Shear: v_wall = rate * sqrt(sigma_ref / rho) (paper: 0.01 sqrt(sigma/rho);
  // for sigma_wall <= 0, sigma_ref = max(|sigma_wall|, 0.02 scale) keeps the
  // rate of the sigma* = 0.02 test).
  double rate = 0.01;        // dimensionless
  // Confine / shear: stop once the top wall is higher above the bottom wall
  // than max_height_ratio times its height at the stage start. Under tension
  // a torn sample lets the wall leave with the disks attached to it, and the
  // stage would otherwise run on to max_time with nothing left to measure.
  // Unset (infinite): kDefaultTornHeightRatio where sigma_star < 0, else none.
  double max_height_ratio = std::numeric_limits<double>::infinity();  // dimensionless
};

// Bounds in force where a stage sets none (StageSpec::max_time,
// max_height_ratio). 100000 steps: the studies' longest densification took
// 68000 (tests that come to rest take ~50). 1.5: a test that holds dilates by
// a few percent at most.
constexpr std::int64_t kDefaultMaxSteps = 100000;  // steps (aggregate, densify, confine)
constexpr double kDefaultTornHeightRatio = 1.5;   // dimensionless (confine, shear; sigma_star < 0)

// Default displacement per step / <d> at the stage's reference speed.
double default_step_fraction(StageKind k);

struct StageProgress {
  StageKind kind = StageKind::Aggregate;
  std::int64_t steps = 0;    // steps done in this stage
  double time0 = 0.0;        // world time at the stage start, s
  double dt = 0.0;           // s
  double sigma_wall = 0.0;   // Pa
  double v_ref = 0.0;        // m/s
  double ke0 = 0.0;          // J/m (aggregate)
  int calm_steps = 0;        // consecutive steps meeting the equilibrium criterion
  bool done = false;
  bool timed_out = false;    // stopped by max_time, not by its criterion
  double height0 = 0.0;      // top wall height above the bottom wall at the stage start, m
  double x_shift0 = 0.0;     // top wall x shift at the stage start, m
  double v_wall = 0.0;       // m/s (shear)
  int attached = 0;          // disks attached to the walls (shear)
  std::vector<double> x_start;  // by disk id: unwrapped x at the shear start, m
  std::vector<double> y_start;  // by disk id, m
};

// Whether the shear test's parameters were assigned (confine or shear did it).
struct ProtocolState {
  bool test_started = false;
  bool creep_saved = false;
  double creep_correction = 0.0;  // the case's solver.creep_correction (construction stages use 0)
};

// Applies the stage's setting to the world (laws, bond creation, wall
// control, time step; at the first test stage, the initial law on every
// contact; at the shear start, disks touching a wall are attached to it).
StageProgress begin_stage(World& world, const StageSpec& spec, const ProtocolLaws& laws,
                          ProtocolState& protocol);

// One time step and the stage's criterion; true once the stage is done.
bool advance_stage(World& world, const StageSpec& spec, const ProtocolLaws& laws,
                   StageProgress& progress);

// The stage's height bound in force (infinite: none).
double stage_max_height_ratio(const StageSpec& spec);
// The stage's simulated-time bound in force, s (infinite: none); the default
// one is kDefaultMaxSteps steps of the stage's dt.
double stage_max_time(const StageSpec& spec, const StageProgress& progress);
// Whether a confine or shear stage's top wall is past its height bound times
// its start height (false for the other kinds).
bool stage_torn(const World& world, const StageSpec& spec, const StageProgress& progress);
// Shear strain of the stage so far: (x_shift - x_shift0) / height.
double stage_gamma(const World& world, const StageProgress& progress);
// Mass-weighted rms speed of the free disks, m/s: the equilibrium criterion's
// measure, robust to a few rattlers (a spinning loose cluster in a pore keeps
// its energy for ever).
double rms_disk_speed(const World& world);

}  // namespace cemcd
