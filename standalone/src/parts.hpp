// The contacts split into blocks that share no solver body, for sweeping
// them on several threads (solver.threads >= 2).
//
// Why this split: the disks are in cell order (rows of cells bottom to top,
// renumbered every 64 neighbour rebuilds) and the contacts are sorted by
// their first disk, so cutting the disk indices into P equal ranges cuts the
// sample into P horizontal slabs and the contact list into P contiguous
// ranges. A solver body's part is its index range (the bottom wall: part 0,
// the top wall: part P-1; a disk attached to a wall is that wall's body).
// A contact whose two bodies are both in the part of its range is "inside";
// every other contact in the solve is a "separator" contact (the slab
// interfaces: a few % of the contacts at 10,000 disks).
//
// The sweep over this split (nlgs.hpp, sweep_parts) visits each part's
// inside contacts in the usual interleaved order, the parts side by side,
// then the separator contacts in index order. Inside contacts of different
// parts touch disjoint bodies, so their updates commute exactly: the result
// is the same bits whether the parts run on P threads or one after the other
// on one. It depends on P (another Gauss-Seidel order), not on the machine.
// The split is rebuilt every step (one pass over the contacts): it depends
// only on the contact list and on which disks are attached to a wall.
#pragma once

#include <cstdint>
#include <vector>

#include "cemcd/state.hpp"
#include "constraints.hpp"

namespace cemcd::detail {

struct Parts {
  int n = 0;                               // parts (0: not split)
  std::vector<std::size_t> begin;          // n + 1 bounds of the parts' contact index ranges
  std::vector<std::uint8_t> inside;        // per contact: 1 if in the solve and inside its range's part
  std::vector<std::uint32_t> separator;    // the other contacts in the solve, in index order
};

// Split the contacts of s (with this step's constraints cs) into n_parts >= 2.
void build_parts(const WorldState& s, const std::vector<Constraint>& cs, int n_parts, Parts& out);

// f(g, begin, end) for every part g and its contact index range, on
// parts.n OpenMP threads when `parallel` (one after the other otherwise).
template <class F>
void for_each_part(const Parts& parts, bool parallel, F&& f) {
#pragma omp parallel for num_threads(parts.n) schedule(static, 1) if (parallel)
  for (int g = 0; g < parts.n; ++g) f(g, parts.begin[g], parts.begin[g + 1]);
}

}  // namespace cemcd::detail
