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

// 128 bytes. The lever arms come with the bodies (SolverBody::r). The inverse
// of the sticking block is precomputed in single precision: it only has to be
// a good preconditioner, since the accepted impulses satisfy u' = 0 exactly at
// the fixed point whatever its rounding (and every slide/roll case is solved
// on the exact block). Thresholds and the gap bias stay double: in single
// precision they would break exact sticking and exact touching.
struct Constraint {
  std::int32_t a = 0, b = 0;  // solver body indices (disks, then bottom wall, top wall)
  std::int32_t contact = 0;   // index of the persistent contact (for storing impulses)
  float k[6] = {0, 0, 0, 0, 0, 0};  // inverse sticking block: nn, nt, nr, tt, tr, rr
  std::int32_t pad = 0;
  double nx = 0.0, ny = 0.0;  // unit normal i -> j
  double mu = 0.0;            // sliding friction coefficient
  double mur = 0.0;           // rolling threshold length mu_r * l, m (0: no rolling resistance)
  double bias = 0.0;          // added to u_n: gap/dt unbonded (predicted gap), (gap - gap0)/dt bonded, m/s
  double bias_t = 0.0;        // added to u_t: creep_t/dt (bonded), m/s
  double bias_r = 0.0;        // added to w_r: creep_r/dt (bonded), rad/s
  double fa = 0.0;            // tensile impulse threshold f_a dt (0 unless bonded), N s/m
  double p[3] = {0.0, 0.0, 0.0};  // accumulated impulses (n, t, r)
};

// Contact status after a local solve (LMGC90-style counts).
enum class Status : std::uint8_t { Open, Stick, Slide, Roll };

}  // namespace cemcd::detail
