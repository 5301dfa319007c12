// Sample generation (paper Sec. III A 1; docs/model.md, "The protocol").
#pragma once

#include <cstdint>

#include "cemcd/types.hpp"

namespace cemcd {

struct SampleDef {
  int n = 10000;               // number of disks
  std::uint64_t seed = 1;      // random seed (same seed, same sample)
  double d_mean = 0.01;        // mean diameter <d>, m
  double d_min = 0.4;          // smallest diameter / <d>
  double d_max = 1.6;          // largest diameter / <d>
  double spacing = 1.6;        // grid spacing / <d>
  double v_max = 0.01;         // largest initial speed, m/s
};

// Disks with diameters uniform in [d_min, d_max] <d>, placed at random on
// the nodes of a ceil(sqrt n) x ceil(n / ceil(sqrt n)) square grid (sqrt(n) x
// sqrt(n) for a square n) of the given spacing, in a box periodic in x (width
// = grid width) between a bottom wall at y = 0 and a top wall at the grid
// height; random velocities, magnitude uniform in [0, v_max], direction
// uniform, less their mass-weighted mean (zero total momentum: in a periodic
// box a net drift never dies out, and the aggregation would never come to
// rest). Fills def.disks, periodic_width, bottom_wall, top_wall.
void generate_sample(const SampleDef& sample, WorldDef& def);

// The benchmark's sample (`cemcd bench`, also the unit tests'): a dense,
// disordered, fully bonded packing of n disks, built without simulation at
// any n: a triangular lattice of spacing <d> = 0.01 m with 15 % of its sites
// left empty at random and radii 0.5 <d> (1 - 0.002 u), so every neighbour
// pair is within delta_c; periodic in x between a bottom and a top wall
// touching the first and last rows; the paper's initial law (h = 0.1,
// sigma_a = 30 kPa, mu_s = 0.3, mu_r = 0.0167), bonds on touching pairs;
// solver dt 1e-3 s, tol 1e-4, tol_max 1e-2, max_iter 1000. The draw uses
// std::mt19937_64 and std::shuffle (the same sample for the same seed with
// one standard library).
WorldDef lattice_packing(long n, unsigned seed);

// A portable uniform draw in [0, 1) from a 64-bit generator state
// (splitmix64): the same numbers on every platform and standard library.
struct Random {
  std::uint64_t state;
  explicit Random(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

}  // namespace cemcd
