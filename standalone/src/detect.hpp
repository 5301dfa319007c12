// Neighbour detection: a cell grid (linear in N) with periodic images in x.
#pragma once

#include "cemcd/state.hpp"

namespace cemcd::detail {

// Detection margin: pairs closer than this are kept as contacts, m.
double detection_margin(const WorldState& s);

// Rebuild the contact list: every pair (and disk-wall pair) with a gap below
// the margin, merged with the old list so that impulses and bonds persist.
// Bonded contacts are kept whatever their gap (rupture decides their fate).
// Every so many rebuilds the disks are first renumbered into cell order.
void rebuild_contacts(WorldState& s);

// Renumber the disks into cell order now (contacts and loads follow).
void sort_disks_into_cell_order(WorldState& s);

// Largest overlap between two disks, for the input check: {i, j, overlap m}.
struct Overlap {
  std::int32_t i = -1, j = -1;
  double overlap = 0.0;
};
Overlap largest_overlap(const WorldState& s);

}  // namespace cemcd::detail
