// World: disks, walls, x-periodicity and cemented bonds, advanced one
// non-smooth contact dynamics step at a time (Moreau-Jean, NLGS).
// The core does no I/O: callers read the state and the views below.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "cemcd/accuracy.hpp"
#include "cemcd/state.hpp"
#include "cemcd/types.hpp"

namespace cemcd {

// What one step did (LMGC90-style: convergence norms and contact status counts).
struct StepReport {
  int iterations = 0;        // NLGS sweeps done
  bool converged = false;    // false: stopped at max_iter
  double residual_qm = 0.0;  // quadratic mean of impulse changes / mean impulse at the last check
  double residual_max = 0.0; // largest impulse change / mean impulse at the last check
  int n_constraints = 0;     // neighbour pairs in the solve
  int n_open = 0;            // ... carrying no force (unbonded apart, or bonded at full tension f_a)
  int n_stick = 0;           // ... closed, sticking, not rolling
  int n_slide = 0;           // ... closed, sliding at the Coulomb bound
  int n_roll = 0;            // ... closed, rolling at the rolling bound (not sliding)
  int bonds_broken = 0;      // during this step
  int bonds_formed = 0;      // during this step
  int drift_moves = 0;       // moves along a steady drift (solver.extrapolate)
  double drift_sweeps = 0.0; // sweeps of the drift those moves stood for
  int solves = 0;            // newton: linear solves (one sparse LDL^T back-substitution each)
  int factorizations = 0;    // newton: sparse LDL^T factorizations
  // The solver's estimate of the relative velocity error (M-norm) it
  // stopped at: newton, its last step's change; nlgs, the geometric tail
  // change x q / (1 - q) of the velocity change per sweep between its last
  // checks (q their ratio; infinite when they do not shrink). Reported, not
  // nlgs's stopping rule.
  double velocity_estimate = std::numeric_limits<double>::quiet_NaN();
};

// Where a step's solve stands, for a benchmark's observer (World::set_solve_observer):
// the work done so far in this step. The observer may read World::state() (the
// impulses and velocities of the iterate) but must not change it.
struct SolveProgress {
  int sweeps = 0;               // NLGS sweeps (each visits every contact once)
  int solves = 0;               // linear solves
  int factorizations = 0;       // sparse factorizations
  std::int64_t local_solves = 0;// contact updates and local classifications
  double estimate = std::numeric_limits<double>::quiet_NaN();  // the solver's own error estimate
  bool solved = false;          // the solve has ended: the impulses and velocities are its answer (once a step)
};

// A contact as reported to the outside (contacts.csv).
struct ContactView {
  std::int32_t i = 0;   // disk id (case-file order)
  std::int32_t j = 0;   // disk id, or kBottomWall / kTopWall
  Vec2 n;               // unit normal from i to j
  Vec2 point;           // contact point (middle of the gap), m, wrapped into the periodic cell
  Vec2 branch;          // vector from i's centre to j's centre (its periodic image), m; walls: 2*(point - x_i)
  double fn = 0.0;      // normal force, N/m, compression positive (average over the last step)
  double ft = 0.0;      // tangential force on j along perp(n), N/m
  double m = 0.0;       // rolling couple on i, N (-m on j)
  double gap = 0.0;     // m, negative = overlap
  double l = 0.0;       // mean diameter of the pair (wall: the disk's diameter), m
  bool bonded = false;
};

// A disk as reported to the outside, by case-file id.
struct DiskView {
  std::int32_t id = 0;
  double x = 0.0, y = 0.0, theta = 0.0;  // m, m, rad (x wrapped into [0, width) if periodic)
  double vx = 0.0, vy = 0.0, w = 0.0;    // m/s, m/s, rad/s
  double r = 0.0;                        // m
  std::uint8_t flags = 0;                // DiskFlag bits
};

// The checks a restored state passes before a World takes it (a checkpoint,
// a YADE save): array sizes, disk ids, contact indices and order, finite
// numbers, the bounds of the settings and of the disks' arithmetic. Throws
// InputError ("state: contact 12: ...").
void check_world_state(const WorldState& state);

class World {
 public:
  // Validates the definition; throws InputError naming the key or disk.
  explicit World(const WorldDef& def);
  // Restores a world from a saved state (checkpoint); throws InputError
  // ("state: ...") unless check_world_state() accepts it.
  explicit World(WorldState state);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  // One time step: detect, prepare, warm start, solve, store, integrate, bonds.
  StepReport step();

  // --- control (stages use these) ---
  void set_laws(const ContactLaw& bonded, const ContactLaw& unbonded);
  void set_kinetics(const BondKinetics& kinetics);
  // The [solver] settings, all groups or the solver's own (checked; a new dt
  // rescales the stored impulses, which are forces x dt).
  void set_settings(const Settings& settings);
  void set_solver(const SolverSettings& solver);
  void set_gravity(Vec2 g);
  // Every pair with gap < delta_c * l becomes bonded now, with a fresh rupture
  // zone (pairs already bonded are re-anchored at their present position).
  int bond_close_pairs();
  // Bonds are broken by hand (all of them): the contacts take the unbonded law.
  void break_all_bonds();
  // Top wall: vertical motion under a constant imposed stress sigma [Pa,
  // compression positive], solved inside the NLGS with the wall's mass; or held.
  void set_top_wall_stress(double sigma_pa);
  void hold_top_wall();
  void set_top_wall_mass(double kg_per_m);
  // Horizontal velocity of the top wall [m/s] (its x_shift accumulates it).
  void set_top_wall_velocity_x(double vx);
  // Disks touching a wall now (bonded to it, within delta_c * 2r of it, or
  // pressed on it) move rigidly with that wall from now on: no relative
  // motion, no rotation. Returns how many were attached.
  int attach_disks_touching_walls();
  void detach_disks_from_walls();
  // Velocities of all free disks set to zero (used between stages, optional).
  void zero_velocities();

  // --- read-only views ---
  const WorldState& state() const;
  std::size_t n_disks() const;
  double time() const;
  std::int64_t step_index() const;
  std::vector<DiskView> disks() const;   // sorted by id
  // Contacts that touch (gap <= 1e-9 l), carry a force, or are bonded; sorted by (i, j).
  std::vector<ContactView> contacts() const;
  const StepReport& last_report() const;
  double kinetic_energy() const;         // of the disks, J/m
  double top_wall_vy() const;            // m/s
  double top_wall_force_y() const;       // average force of the disks on the top wall over the last step, N/m (upward +)

  // --- benchmarking hooks (no timing inside the core; the caller times) ---
  // Prepares this step's constraints as step() would and runs exactly
  // `sweeps` NLGS sweeps on them, leaving the state unchanged. Returns the
  // number of contact updates done (sweeps x constraints).
  std::int64_t benchmark_sweeps(int sweeps);
  // Called after every unit of solver work inside step() (empty: none).
  void set_solve_observer(std::function<void(const SolveProgress&)> observer);
  // The natural-map residual (cemcd/accuracy.hpp) of the impulses and
  // velocities now, on the constraints of the step under way or just done.
  NaturalMapResidual natural_map_residual() const;
  // Bytes held by the state and the solver scratch (vector capacities).
  std::size_t memory_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cemcd
