// Nonlinear Gauss-Seidel over the contact constraints (Jean-Moreau contact
// dynamics). Each stage is a free function over flat arrays: prepare, warm
// start, sweep, check, store. The sweep never touches disk objects: it reads
// the constraint scratch cs[k], updates the impulses of contacts[k] in place
// and the velocities of the solver bodies.
//
// Visiting order: the contacts are sorted by their first disk (and the disks
// are in cell order), so neighbours in the list share a body. Every pass
// visits them in kStride interleaved runs (contact r * run + k at position
// kStride * k + r), which keeps successive updates on different bodies (no
// store-to-load stall) while each run stays a sequential stream.
#pragma once

#include <vector>

#include "cemcd/state.hpp"
#include "constraints.hpp"
#include "parts.hpp"

namespace cemcd::detail {

constexpr std::size_t kStride = 4;

// The laws and step constants the passes derive per-contact values from.
SolveLaws solve_laws(const WorldState& s);

// Build this step's scratch beside the persistent contacts (cs has the
// contacts' size afterwards). Contacts outside the solve (both sides on one
// rigid body, or nothing can move) get a < 0 and zero impulses; a contact
// without rolling resistance gets a zero rolling impulse. The impulses of the
// last step are the starting guess.
void prepare(WorldState& s, std::vector<Constraint>& cs);

// Apply the starting impulses to the free velocities.
void warm_start(const WorldState& s, const std::vector<Constraint>& cs, std::vector<SolverBody>& bodies);

// Multiplies every contact's accumulated impulse by `fraction` (solver.warm_start
// < 1), before the warm start applies them.
void scale_impulses(WorldState& s, double fraction);

// warm_start() over a split (parts.hpp), in the order of sweep_parts.
void warm_start_parts(const WorldState& s, const std::vector<Constraint>& cs, const Parts& parts,
                      std::vector<SolverBody>& bodies, bool parallel = true);

// One Gauss-Seidel pass: each contact's local problem solved exactly against
// the current velocities; only the change of its accumulated impulse is
// applied, scaled by the relaxation factor (1: plain NLGS; 1 < relax < 2:
// successive over-relaxation, projected back into the admissible set).
void sweep(std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
           std::vector<SolverBody>& bodies, const SolveLaws& laws, double relax = 1.0);

// sweep() compiled for the baseline instruction set whatever the CPU (sweep()
// takes an AVX2-encoded copy where the CPU has it; both give the same bits,
// which a unit test checks).
void sweep_baseline_isa(std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                        std::vector<SolverBody>& bodies, const SolveLaws& laws, double relax = 1.0);
// Whether sweep() runs the AVX2-encoded copy on this CPU.
bool sweep_uses_avx2();

// One pass over a split of the contacts (parts.hpp): each part's inside
// contacts in the interleaved order, the parts on parts.n threads when
// `parallel` (OpenMP; one after the other otherwise, or in a build without
// it: the same bits), then the separator contacts in index order.
void sweep_parts(std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                 std::vector<SolverBody>& bodies, const SolveLaws& laws, const Parts& parts, double relax = 1.0,
                 bool parallel = true);

// Convergence, measured without changing anything: the change each contact's
// local solve would make now, relative to the mean impulse (LMGC90 QM/MAX).
struct Residual {
  double qm = 0.0;   // sqrt(mean |dP|^2) / mean |P|
  double max = 0.0;  // max |dP| / mean |P|
  int open = 0, stick = 0, slide = 0, roll = 0;  // status counts
};
Residual check(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
               const std::vector<SolverBody>& bodies, const SolveLaws& laws);

// check() over a split, in the order of sweep_parts, its sums added part by
// part (the same bits on any number of threads; not the bits of check()).
Residual check_parts(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                     const std::vector<SolverBody>& bodies, const SolveLaws& laws, const Parts& parts,
                     bool parallel = true);

// What the passes of other solvers (solver/*.cpp) read of one contact: its
// thresholds and the exact local solution against the current velocities.
struct ContactBounds {
  double fa = 0.0;   // tensile threshold as an impulse, f_a dt (bonded), N s/m
  double mu = 0.0;   // sliding friction coefficient
  double mur = 0.0;  // rolling threshold / S: mu_r l, m
};
ContactBounds contact_bounds(const Contact& ct, const Constraint& c, const SolveLaws& laws);

// Local velocity u = (u_n, u_t, w_r) of contact c with its biases (gap,
// creep), from the current body velocities, m/s, m/s, rad/s.
void local_velocity_of(const Contact& ct, const Constraint& c, const std::vector<SolverBody>& bodies,
                       const SolveLaws& laws, double u[3]);

// The exact local solution of contact c given every other impulse (the
// sweep's update, not applied): impulses and status.
struct LocalSolution {
  double p[3];
  Status status;
};
LocalSolution local_solution_of(const Contact& ct, const Constraint& c, const std::vector<SolverBody>& bodies,
                                const SolveLaws& laws);

// Applies an impulse change (dn, dt, dr) of contact c to its two bodies, as a sweep does.
void apply_impulse_change(const Constraint& c, double dpn, double dpt, double dpr, SolverBody& A, SolverBody& B);

// Creep of the bonded contacts from the end-of-step velocities (the impulses
// are already in the contacts).
void store(const std::vector<Constraint>& cs, WorldState& s);

// A bonded contact in the solve that ended the step open at full tension
// (its bond then holds the new gap: see break_bonds).
bool opened_at_full_tension(const Contact& ct, const Constraint& c, const SolveLaws& laws);

// An intact bond that stuck this step: below its tensile, sliding and rolling
// thresholds (a bond without rolling resistance rolls freely, so never sticks).
bool bond_sticks(const Contact& ct, const Constraint& c, const SolveLaws& laws);

// Number of contacts in the solve.
std::size_t count_active(const std::vector<Constraint>& cs);

// Average force of the disks on solver body `body` over the step, N/m (y).
double force_y_on(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                  std::int32_t body, double dt);

}  // namespace cemcd::detail
