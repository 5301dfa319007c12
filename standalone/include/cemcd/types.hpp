// Plain settings and definitions of the cemcd core. Every field carries its
// unit and default. 2D, quantities per unit thickness: force N/m, stress Pa,
// mass kg/m, torque N (N m/m), impulse N s/m.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cemcd/interval.hpp"

namespace cemcd {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }
// Counterclockwise perpendicular: the contact tangent is t = perp(n).
inline Vec2 perp(Vec2 a) { return {-a.y, a.x}; }

// The cemented-bond contact law (paper Sec. II B, Eqs. 4-8).
// A bonded contact carries f_a = h * l * sigma_a; an unbonded one f_a = 0.
struct ContactLaw {
  double h = 0.1;         // bond width / l, dimensionless
  double sigma_a = 30e3;  // tensile strength of the cement, Pa
  double mu_s = 0.3;      // sliding friction coefficient, dimensionless
  double mu_r = 0.0167;   // rolling friction coefficient (threshold mu_r*l*(f_n+f_a)), dimensionless

  // Largest tension a bond of mean diameter l [m] supports, N/m (Eq. 4).
  double tensile_threshold(double l) const { return h * l * sigma_a; }
};

// The admissible values of each ContactLaw field, read by the core's check
// (world.cpp) and by the law keys of the case file (cli/keys.cpp).
namespace law_bounds {
inline constexpr Interval h = non_negative();
inline constexpr Interval sigma_a = non_negative();  // Pa
inline constexpr Interval mu_s = non_negative();
inline constexpr Interval mu_r = non_negative();
}  // namespace law_bounds

// When contacts become bonded.
enum class BondCreation : std::uint8_t {
  Never,     // no bond ever forms
  Touching,  // contacts within delta_c when bonding is (re)initialised are bonded; later ones are not
  Always,    // also every new contact within delta_c, at every step
};

// Bond kinetics (paper Sec. II B 3, Fig. 6), both relative to l.
// What moves a bonded point towards the edge of Omega (docs/model.md, "Bonds").
// Displacement: all of its motion in the anchor's frame (the paper's rule). Plastic: only
// the steps in which the bond sat at a threshold (opening at f_a, sliding,
// rolling); a step in which it stuck moves the zone with it, so the NLGS
// residual (creep) of a rigid bond cannot break it. In the converged model a
// sticking bond does not move, so both agree; with a finite tolerance they
// differ (docs/studies.md: the steady shears' dt and tol dependence).
// With Plastic no tangential or rolling creep is steered back (the gap's is).
enum class BondRupture : std::uint8_t {
  Displacement,
  Plastic,
};

struct BondKinetics {
  double delta_c = 0.005;  // creation gap / l, dimensionless
  double omega = 0.005;    // radius of the rupture zone Omega / l, dimensionless
  BondCreation creation = BondCreation::Touching;
  BondRupture rupture = BondRupture::Displacement;
};

// As law_bounds, for BondKinetics. omega = 0 would break every bond at its
// first move.
namespace kinetics_bounds {
inline constexpr Interval delta_c = non_negative();
inline constexpr Interval omega = positive();
}  // namespace kinetics_bounds

// How a step's contact impulses are solved (solver.method; docs/solver.md).
enum class SolverMethod : std::uint8_t {
  Nlgs,      // nonlinear Gauss-Seidel sweeps until tol / tol_max (the paper's method)
  Newton,    // active-set Newton: NLGS sweeps guess the statuses, a sparse LDL^T solve does the rest
  ProximalNlgs,  // NLGS sweeps on the proximal problem, to tol / tol_max on its natural-map residual
  Admm,      // ADMM on the proximal problem with a sparse LDL^T of the velocity system, to tol / tol_max
};

// The settings of a case's [solver] table come in three groups, by the part
// of the code that reads them; each is described once, with its key, in the
// registry (cemcd/solver_settings.hpp), which says its group.

// The time step's own settings (integrate.cpp, detect.cpp).
struct StepSettings {
  double dt = 1e-4;            // time step, s
  double verlet_margin = 0.1;  // neighbour-list margin / smallest diameter, dimensionless
};

// The bonds' settings (nlgs.cpp's creep bias).
struct BondSettings {
  // Fraction of an intact bond's creep (gap, slip and rotation drift while it
  // sticks, left by the NLGS tolerance) steered back at the next step. Without
  // it the drift of a loaded sample at rest accumulates until bonds leave
  // Omega and the sample collapses spontaneously; 1 (full correction) heats
  // moving clusters. Dimensionless, in [0, 1].
  double creep_correction = 0.2;
};

// The contact solver's own settings (src/solver/, nlgs.cpp).
struct SolverSettings {
  double tol = 1e-6;      // NLGS convergence: quadratic mean of impulse changes / mean impulse, dimensionless
  double tol_max = 1e-4;  // NLGS convergence: largest impulse change / mean impulse, dimensionless
  int max_iter = 2000;    // NLGS sweeps per step, cap (reaching it is reported, never silent)
  int check_every = 5;    // NLGS sweeps between two convergence checks
  double relax = 1.0;     // NLGS over-relaxation of sticking updates, in (0, 2); 1 = plain Gauss-Seidel (see README: >1 fails on some indeterminate bonded systems), dimensionless
  // Following a steady drift of the NLGS (see src/extrapolate.hpp): the
  // largest move along it, in sweeps of the drift; 0: plain NLGS. Sweeps.
  double extrapolate = 0.0;
  // Fraction of the last step's impulses the NLGS starts from (warm start).
  // Why < 1: the contact forces of a hyperstatic rigid packing are not
  // unique; a full warm start carries any self-stress (a part of the forces
  // the load does not need) from step to step, and in a shear of fixed
  // x-period it was measured to grow (docs/solver.md, warm_start). A fraction w
  // lets it decay as w^steps while the solve restores the forces the step
  // needs. 1: the full warm start (Box2D's, the default). Dimensionless, in [0, 1].
  double warm_start = 1.0;
  // Threads of the NLGS sweep and check. 1: the whole contact list in one
  // Gauss-Seidel order. n >= 2: the contacts split into n slabs that share no
  // body, swept side by side, then the contacts between slabs (see
  // src/parts.hpp): another order, so other bits, but the same bits for the
  // same n on any machine or number of cores. In [1, kMaxSolverThreads].
  int threads = 1;
  SolverMethod method = SolverMethod::Nlgs;  // solver.method
  // newton: stop once the solver's estimate of the velocity error
  // (M-norm of the last correction / M-norm of the velocities) is below
  // this. Dimensionless.
  double velocity_tol = 1e-4;
  // newton, nlgs_proximal, admm: they solve the step's proximal problem (src/solver/
  // proximal.hpp): each contact takes its impulse change over the step as a
  // spring of stiffness proximal_stiffness / (W_jj dt^2); larger is closer
  // to rigid (the rigid problem is ill-posed: docs/solver.md). Dimensionless.
  double proximal_stiffness = 1e6;
  int newton_sweeps = 2;      // newton: NLGS sweeps before each status guess, sweeps
  int newton_max_solves = 40; // newton: linear solves per step at most, solves
  // admm (src/solver/admm.hpp): the starting penalty R = admm_penalty x W_jj /
  // sqrt(proximal_stiffness) per row, adapted every admm_adapt_every
  // iterations (0: fixed) by residual balancing; the z-step over-relaxed by
  // admm_relaxation. Measured on the fixtures (docs/solver.md): 1 suits the
  // cemented ones, the cohesionless ones move to ~30. Dimensionless; iterations.
  double admm_penalty = 1.0;
  double admm_relaxation = 1.6;  // in [1, 1.9]; 1: none
  int admm_adapt_every = 20;
  int admm_iterations = 2000;    // admm: ADMM iterations at most, before the proximal sweeps that polish
};
inline constexpr int kMaxSolverThreads = 64;  // bound of SolverSettings::threads

// The three groups together: what the registry reads and writes.
struct Settings {
  StepSettings step;
  BondSettings bond;
  SolverSettings solver;
};

// The admissible values of each setting, written once: the registry
// (solver_settings.cpp), hence the core's check and the case-file parser,
// reads them.
namespace step_bounds {
inline constexpr Interval dt = positive();  // s
inline constexpr Interval verlet_margin = positive();
}  // namespace step_bounds
namespace bond_bounds {
inline constexpr Interval creep_correction = fraction();
}  // namespace bond_bounds
namespace solver_bounds {
inline constexpr Interval tol = positive();
inline constexpr Interval tol_max = positive();
inline constexpr Interval max_iter = at_least(1);      // sweeps
inline constexpr Interval check_every = at_least(1);   // sweeps
inline constexpr Interval relax = open_between(0.0, 2.0);  // 2 and above diverge; 1: plain Gauss-Seidel
inline constexpr Interval extrapolate = non_negative();  // sweeps; 0: off
inline constexpr Interval warm_start = fraction();
inline constexpr Interval threads = between(1.0, kMaxSolverThreads);
inline constexpr Interval velocity_tol = positive();
inline constexpr Interval proximal_stiffness = at_least(1.0);  // 1: W doubled
inline constexpr Interval newton_sweeps = at_least(0);      // sweeps
inline constexpr Interval newton_max_solves = at_least(1);  // solves
inline constexpr Interval admm_penalty = positive();
inline constexpr Interval admm_relaxation = between(1.0, 1.9);
inline constexpr Interval admm_adapt_every = non_negative();  // iterations
inline constexpr Interval admm_iterations = non_negative();   // iterations
}  // namespace solver_bounds

// The names of solver.method, in SolverMethod order.
inline const char* method_name(SolverMethod m) {
  switch (m) {
    case SolverMethod::Nlgs: return "nlgs";
    case SolverMethod::Newton: return "newton";
    case SolverMethod::ProximalNlgs: return "nlgs_proximal";
    case SolverMethod::Admm: return "admm";
  }
  return "?";
}

// One disk as given by a case file. Ids are the order of definition.
struct DiskDef {
  double x = 0.0, y = 0.0;  // centre, m
  double r = 0.0;           // radius, m
  double theta = 0.0;       // angle, rad
  double vx = 0.0, vy = 0.0;  // velocity, m/s
  double w = 0.0;             // angular velocity, rad/s
  bool fixed = false;         // never moves
  double fx = 0.0, fy = 0.0;  // constant external force, N/m
  double torque = 0.0;        // constant external torque, N
};

// Everything the core needs to build a world.
struct WorldDef {
  Vec2 gravity{0.0, 0.0};                // m/s^2
  double density = 2600.0;               // kg/m^3 (mass per unit thickness m = rho*pi*r^2)
  std::optional<double> periodic_width;  // m; periodic in x over [0, width)
  std::optional<double> bottom_wall;     // y of a fixed flat wall below the disks, m
  std::optional<double> top_wall;        // y of a flat wall above the disks, m
  std::optional<double> top_wall_mass;   // kg/m; default: rho * width * mean diameter (one layer of disks)
  ContactLaw bonded_law;                 // law of intact bonds
  ContactLaw unbonded_law;               // law of contacts without an intact bond (f_a = 0 whatever h, sigma_a)
  BondKinetics kinetics;
  StepSettings step;                     // [solver] dt, verlet_margin
  BondSettings bond;                     // [solver] creep_correction
  SolverSettings solver;                 // the rest of [solver]
  std::vector<DiskDef> disks;
};

// The definition's settings as the registry reads them (solver_settings.hpp),
// and back.
inline Settings settings_of(const WorldDef& d) { return {d.step, d.bond, d.solver}; }
inline void set_settings(WorldDef& d, const Settings& s) {
  d.step = s.step;
  d.bond = s.bond;
  d.solver = s.solver;
}

// As law_bounds, for the numbers of WorldDef that have a sign (a wall's y and
// the gravity may be any finite number).
namespace world_bounds {
inline constexpr Interval density = positive();         // kg/m^3
inline constexpr Interval periodic_width = positive();  // m (and more than two diameters: world.cpp)
inline constexpr Interval top_wall_mass = positive();   // kg/m
}  // namespace world_bounds

// Bad input: names the offending key (or disk) and what was expected.
class InputError : public std::runtime_error {
 public:
  InputError(std::string key, const std::string& what)
      : std::runtime_error(key + ": " + what), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// A state the model cannot represent any more, reached from inputs that
// pass their checks but together are absurd (e.g. initial speeds that carry
// disks beyond the periodic images a contact can record in one step): the
// step stops with what went wrong, as a bad input would.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Contact endpoints that are walls (contacts.csv convention).
inline constexpr std::int32_t kBottomWall = -1;
inline constexpr std::int32_t kTopWall = -2;

}  // namespace cemcd
