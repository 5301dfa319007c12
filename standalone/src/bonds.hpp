// Bond kinetics (paper Sec. II B 3, Fig. 6): creation under delta_c, rupture
// once the bonded material point leaves the zone Omega fixed to the anchor.
#pragma once

#include <vector>

#include "cemcd/state.hpp"
#include "constraints.hpp"

namespace cemcd::detail {

// Anchor a bond at the present configuration: remember B's material point at
// the contact and where it is in A's frame.
void anchor_bond(const WorldState& s, Contact& c);

// Distance the bonded material point has moved in the anchor's frame, m.
double bond_displacement(const WorldState& s, const Contact& c);

// Plastic rupture (BondRupture::Plastic): if the bond stuck this step (known
// from the step's constraint), move its zone by what its point moved in the
// step (creep), so that only the motion at a threshold counts towards Omega.
// Runs after update_positions(), which it undoes to find the step's start.
void shift_zone_if_stuck(const WorldState& s, Contact& c, const Constraint& con, const SolveLaws& laws);

// Why a bond that leaves Omega this step breaks (cemcd::BreakCause), from the
// step's impulses against its thresholds, within the relative 1e-9 the NLGS
// status uses: at the tensile threshold (S = P_n + f_a dt = 0: the bond is
// open, every bound is zero) -> Tension; else at the Coulomb and/or rolling
// bound -> Sliding, Rolling or Mixed; else Stuck. Without rolling resistance
// (mu_r = 0) rolling is free: a bond below the tensile and sliding bounds
// counts as Rolling, a sliding one as Sliding. Without the step's constraint,
// or outside the solve (both sides driven), Stuck.
BreakCause rupture_cause(const Contact& c, const Constraint* con, const SolveLaws& laws);

// Break every bond whose point has left Omega * l. Returns the number broken,
// and lists each in s.last_breaks (where, and rupture_cause).
// First, a bond that opened at full tension during the step (known from the
// step's constraints, if given) takes its new gap as the one it holds.
int break_bonds(WorldState& s, const std::vector<Constraint>* step_constraints = nullptr);

// Bond every unbonded contact with gap < delta_c * l (re-anchor bonded ones
// too when reanchor is set). Returns the number of new bonds.
int form_bonds(WorldState& s, bool reanchor);

}  // namespace cemcd::detail
