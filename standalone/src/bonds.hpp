// Bond kinetics (paper Sec. II B 3, Fig. 6): creation under delta_c, rupture
// once the bonded material point leaves the zone Omega fixed to the anchor.
#pragma once

#include "cemcd/state.hpp"

namespace cemcd::detail {

// Anchor a bond at the present configuration: remember B's material point at
// the contact and where it is in A's frame.
void anchor_bond(const WorldState& s, Contact& c);

// Distance the bonded material point has moved in the anchor's frame, m.
double bond_displacement(const WorldState& s, const Contact& c);

// Break every bond whose point has left Omega * l. Returns the number broken.
int break_bonds(WorldState& s);

// Bond every unbonded contact with gap < delta_c * l (re-anchor bonded ones
// too when reanchor is set). Returns the number of new bonds.
int form_bonds(WorldState& s, bool reanchor);

}  // namespace cemcd::detail
