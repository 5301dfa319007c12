// The plain-data contact constraint the NLGS works on: rebuilt every step by
// prepare() from the persistent contacts, never touching disk objects.
//
// Local frame of a contact between solver bodies a (side i) and b (side j),
// lever arms ra = A.r, rb = B.r:
// n points from i to j, t = perp(n). Local velocities (opening positive):
//   u_n = (v_b - v_a).n
//   u_t = (v_b - v_a).t - w_b rb - w_a ra          (sliding of j on i)
//   w_r = w_a - w_b                                 (paper Eq. 8)
// Impulses P = (P_n, P_t, P_r) act on b as  P_n n + P_t t  and couple -rb P_t - P_r,
// on a as -(P_n n + P_t t) and couple -ra P_t + P_r. So u = W P + q with the
// local Delassus matrix W = sum_bodies J M^-1 J^T, symmetric, W_nr = 0:
//   W_nn = sum imx nx^2 + imy ny^2        W_nt = sum imx nx tx + imy ny ty
//   W_tt = sum imx tx^2 + imy ty^2 + iI_a ra^2 + iI_b rb^2
//   W_tr = iI_b rb - iI_a ra               W_rr = iI_a + iI_b
#pragma once

#include <cstdint>

namespace cemcd::detail {

// 64 bytes, one cache line: the scratch the NLGS needs beside contact k of
// WorldState::contacts (same index), rebuilt by prepare() every step. The
// accumulated impulses are not here: the sweep updates Contact::impulse in
// place. What is cheap to derive is not stored either: the friction
// coefficients and the tensile threshold come from the contact's law (its
// bonded flag) and l, the creep biases from Contact::creep_t / creep_r.
//
// The inverse of the sticking block is precomputed in single precision: it
// only has to be a good preconditioner, since the accepted impulses satisfy
// u' = 0 exactly at the fixed point whatever its rounding (and every
// slide/roll case is solved on the exact block). Normals, thresholds and the
// gap bias stay double: in single precision they would break exact
// sticking, exact touching and the conservation of angular momentum.
struct alignas(64) Constraint {
  double nx = 0.0, ny = 0.0;  // unit normal i -> j
  double bias = 0.0;          // added to u_n: gap/dt unbonded (predicted gap), (gap - gap0)/dt bonded, m/s
  double l = 0.0;             // mean diameter (wall: the disk's diameter), m: mu_r l, f_a = h l sigma_a
  float k[6] = {0, 0, 0, 0, 0, 0};  // inverse sticking block: nn, nt, nr, tt, tr, rr
  std::int32_t a = -1, b = -1;      // solver body indices (disks, then bottom wall, top wall); a < 0: not in the solve
};
static_assert(sizeof(Constraint) == 64, "Constraint: one cache line");

// What the sweep derives per contact from the laws and the step (shared by
// prepare, sweep, check and store so that every pass computes the same bits).
struct SolveLaws {
  double mu_s[2] = {0.0, 0.0};     // by Contact::bonded
  double mu_r[2] = {0.0, 0.0};
  double h = 0.0, sigma_a = 0.0;   // bonded law's tensile threshold h l sigma_a
  double dt = 0.0;                 // s
  double beta = 0.0;               // creep correction fraction
};

// Contact status after a local solve (LMGC90-style counts).
enum class Status : std::uint8_t { Open, Stick, Slide, Roll };

}  // namespace cemcd::detail
