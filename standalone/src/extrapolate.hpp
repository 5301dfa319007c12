// Following a steady drift of the NLGS (solver.extrapolate > 0).
//
// Why: a bonded, hyperstatic network under a kinematic load (the shear) has
// no sticking solution until enough contacts reach a threshold. The NLGS
// then changes the impulses by nearly the same vector d at every sweep while
// the contacts reach their cones one by one (measured on a 1,024-disk shear at
// sigma* = 0.02: the change per sweep stays at ~1.1e-5 of the mean impulse
// for 3,000 sweeps while the rolling count grows by one every ~50 sweeps;
// tol 1e-5 sits on that plateau, so most steps end at the sweep cap).
// A translation has no fixed point to extrapolate to (Anderson mixing sees
// dF ~ 0: measured 1.6x fewer sweeps and no gain in time), but it can be
// followed. When two successive one-sweep changes d_prev, d point the same
// way (cosine > kDriftCosine), the impulses move by
//   P <- proj_C(P + alpha d),   alpha = min(alpha_max, rho / (1 - rho)),
// rho = d.d_prev / |d_prev|^2 the contraction along d: rho / (1 - rho) is
// the rest of the geometric series d (rho + rho^2 + ...), so a linear mode
// converging at rate rho goes to its limit (Aitken) and a translation
// (rho >= 1) moves by alpha_max sweeps' worth. proj_C clamps every contact
// into its admissible set (P_n >= -f_a dt, |P_t| <= mu_s (P_n + f_a dt),
// |P_r| <= mu_r l (P_n + f_a dt)): the contacts the move carries past their
// threshold land on it, as the local solve would put them. The velocities
// are then rebuilt from the free velocities and the impulses. The problem
// solved, the local solves and the convergence check are those of the plain
// NLGS; only the path to the fixed point changes. (Stopping the move at the
// first contact reaching its cone was tried: at 10,000 disks that comes
// within a few sweeps, and the run was no faster than the plain NLGS.)
#pragma once

#include <vector>

#include "cemcd/state.hpp"
#include "constraints.hpp"
#include "parts.hpp"

namespace cemcd::detail {

// Two one-sweep changes count as one drift above this cosine.
constexpr double kDriftCosine = 0.99;
// Sweeps per cycle: two plain sweeps, then two measured ones (d_prev, d)
// (8 was measured: more sweeps per step, 446 against 342 on the 1,024-disk shear).
constexpr int kDriftPeriod = 4;

struct DriftState {
  std::vector<double> x;       // impulses before the measured sweep, then d (3 per contact)
  std::vector<double> d_prev;  // the change of the first measured sweep
  int moves = 0;               // moves this step
  double sweeps_skipped = 0.0; // sum of alpha this step
};

// Start a step's solve (sizes the buffers).
void drift_begin(DriftState& st, std::size_t n_contacts);

// P <- proj_C(P + alpha d) for the contacts in the solve (d: 3 per contact).
// With a split (parts, solver.threads >= 2) the passes run on its parts'
// contact ranges side by side (the same bits for a given split on any number
// of threads; the dot products are then summed range by range, so other bits
// than without it).
void move_along(std::vector<Contact>& contacts, const std::vector<Constraint>& cs, const SolveLaws& laws,
                const double* d, double alpha, const Parts* parts = nullptr);

// Called after sweep number `sweep` (1-based) of a step; measures the drift
// in its cycle and, when it is steady, moves the impulses along it. Returns
// true if it moved them: the caller then rebuilds the velocities.
bool follow_drift(DriftState& st, int sweep, std::vector<Contact>& contacts,
                  const std::vector<Constraint>& cs, const SolveLaws& laws, double alpha_max,
                  const Parts* parts = nullptr);

}  // namespace cemcd::detail
