// The local problem of one contact: the cemented-bond law of the paper
// (Sec. II B), solved exactly on the coupled (normal, tangential, rolling) block.
//
// With S = P_n + f_a dt (the shifted normal impulse; f_a = h l sigma_a, Eq. 4):
//   Signorini shifted by f_a (Eq. 5):   S >= 0,  u_n' >= 0,  S u_n' = 0
//   Coulomb shifted by f_a (Eq. 6):     |P_t| <= mu_s S, sliding only at the bound, opposing u_t'
//   rolling resistance (Eq. 8):         |P_r| <= mu_r l S, rolling only at the bound, opposing w_r'
// where u' = W P + q is the local velocity at the end of the step (q: the
// velocity without this contact's impulse, u_n including the gap bias). The
// cohesion is one line: the cone's apex moves from 0 to -f_a dt.
//
// The exact solution is found by trying the cases (stick, slide +-, roll +-,
// open) in a fixed order and taking the first that satisfies every
// condition; this is deterministic and needs no inner iteration.
#pragma once

#include <cmath>

#include "cemcd/state.hpp"
#include "constraints.hpp"

namespace cemcd::detail {

struct LocalW {
  double nn = 0.0, nt = 0.0, tt = 0.0, tr = 0.0, rr = 0.0;  // W_nr = 0 for disks and flat walls
};

inline LocalW delassus(const SolverBody& A, const SolverBody& B, double nx, double ny, double ra,
                       double rb) {
  const double tx = -ny, ty = nx;
  const double mx = A.imx + B.imx, my = A.imy + B.imy;
  LocalW W;
  W.nn = mx * nx * nx + my * ny * ny;
  W.nt = mx * nx * tx + my * ny * ty;
  W.tt = mx * tx * tx + my * ty * ty + A.iI * ra * ra + B.iI * rb * rb;
  W.tr = B.iI * rb - A.iI * ra;
  W.rr = A.iI + B.iI;
  return W;
}

// Inverse K of the sticking block by cofactors: 3x3, or the (n, t) 2x2 when
// rolling is free (r entries 0). A zero pivot (a contact between two
// immovable bodies) gives K = 0: the contact then does nothing.
inline void invert_block(const LocalW& W, bool rolling, float k[6]) {
  double K[6] = {0, 0, 0, 0, 0, 0};  // nn, nt, nr, tt, tr, rr
  if (rolling) {
    const double c00 = W.tt * W.rr - W.tr * W.tr;
    const double c01 = -(W.nt * W.rr);
    const double c02 = W.nt * W.tr;
    const double det = W.nn * c00 + W.nt * c01;
    if (std::abs(det) > 0.0) {
      const double id = 1.0 / det;
      K[0] = c00 * id;
      K[1] = c01 * id;
      K[2] = c02 * id;
      K[3] = W.nn * W.rr * id;
      K[4] = -(W.nn * W.tr) * id;
      K[5] = (W.nn * W.tt - W.nt * W.nt) * id;
    }
  } else {
    const double det = W.nn * W.tt - W.nt * W.nt;
    if (std::abs(det) > 0.0) {
      const double id = 1.0 / det;
      K[0] = W.tt * id;
      K[1] = -W.nt * id;
      K[3] = W.nn * id;
    }
  }
  for (int q = 0; q < 6; ++q) k[q] = static_cast<float>(K[q]);
}

namespace law {

// Violation of one candidate (0 when it satisfies every condition).
struct Candidate {
  double p[3];
  double violation;
  Status status;
};

inline double neg(double x) { return x < 0.0 ? -x : 0.0; }

// u' = W P + q
inline void local_velocity(const LocalW& W, const double q[3], const double p[3], double u[3]) {
  u[0] = W.nn * p[0] + W.nt * p[1] + q[0];
  u[1] = W.nt * p[0] + W.tt * p[1] + W.tr * p[2] + q[1];
  u[2] = W.tr * p[1] + W.rr * p[2] + q[2];
}

// How far a candidate is from the law, in impulse-like units (velocities are
// weighted by the block's diagonal so that both parts compare).
inline double violation(const LocalW& W, const double q[3], const double p[3], double fa,
                        double mu, double mur, bool rolling, bool t_stick, bool r_stick,
                        bool open) {
  double u[3];
  local_velocity(W, q, p, u);
  const double S = p[0] + fa;
  double v = neg(S);
  const double wn = W.nn > 0.0 ? 1.0 / W.nn : 0.0;
  const double wt = W.tt > 0.0 ? 1.0 / W.tt : 0.0;
  const double wr = W.rr > 0.0 ? 1.0 / W.rr : 0.0;
  if (open) {
    v += neg(u[0]) * wn;
  } else {
    v += std::abs(u[0]) * wn;
  }
  if (t_stick) {
    v += neg(mu * S - std::abs(p[1]));
    if (!open) v += std::abs(u[1]) * wt;
  } else if (!open) {
    // sliding: P_t = -sign(u_t') mu S, so P_t u_t' <= 0
    if (p[1] * u[1] > 0.0) v += std::abs(u[1]) * wt;
  }
  if (rolling) {
    if (r_stick) {
      v += neg(mur * S - std::abs(p[2]));
      if (!open) v += std::abs(u[2]) * wr;
    } else if (!open) {
      if (p[2] * u[2] > 0.0) v += std::abs(u[2]) * wr;
    }
  }
  return v;
}

}  // namespace law

// Exact local solve. q: free local velocity (u_n with bias); P in/out.
// Returns the status of the chosen case.
inline Status solve_local_exact(const LocalW& W, const double q[3], double fa, double mu,
                                double mur, bool rolling, double P[3]) {
  using law::Candidate;
  // Scale for the acceptance tolerance: impulses of the order of q / W.
  const double scale = std::abs(q[0]) / (W.nn > 0 ? W.nn : 1.0) +
                       std::abs(q[1]) / (W.tt > 0 ? W.tt : 1.0) + fa + 1e-300;
  const double tol = 1e-12 * scale;
  Candidate best{{-fa, 0.0, 0.0}, 1e300, Status::Open};

  auto consider = [&](double pn, double pt, double pr, bool t_stick, bool r_stick, bool open,
                      Status st) -> bool {
    if (!std::isfinite(pn) || !std::isfinite(pt) || !std::isfinite(pr)) return false;
    const double p[3] = {pn, pt, pr};
    const double v =
        law::violation(W, q, p, fa, mu, mur, rolling, t_stick, r_stick, open);
    if (v < best.violation) best = Candidate{{pn, pt, pr}, v, st};
    return v <= tol;
  };
  auto done = [&]() {
    P[0] = best.p[0];
    P[1] = best.p[1];
    P[2] = best.p[2];
    return best.status;
  };

  if (rolling) {
    // 1. stick: W P = -q.
    {
      const double c00 = W.tt * W.rr - W.tr * W.tr, c01 = -(W.nt * W.rr), c02 = W.nt * W.tr;
      const double det = W.nn * c00 + W.nt * c01;
      if (std::abs(det) > 0.0) {
        const double id = 1.0 / det;
        const double knn = c00 * id, knt = c01 * id, knr = c02 * id;
        const double ktt = W.nn * W.rr * id, ktr = -(W.nn * W.tr) * id;
        const double krr = (W.nn * W.tt - W.nt * W.nt) * id;
        const double pn = -(knn * q[0] + knt * q[1] + knr * q[2]);
        const double pt = -(knt * q[0] + ktt * q[1] + ktr * q[2]);
        const double pr = -(knr * q[0] + ktr * q[1] + krr * q[2]);
        if (consider(pn, pt, pr, true, true, false, Status::Stick)) return done();
      }
    }
    // 2. stick in t, roll at the bound: P_r = s mur S.
    for (int s = -1; s <= 1; s += 2) {
      const double a11 = W.nn, a12 = W.nt;
      const double a21 = W.nt + W.tr * s * mur, a22 = W.tt;
      const double b1 = -q[0], b2 = -q[1] - W.tr * s * mur * fa;
      const double det = a11 * a22 - a12 * a21;
      if (!(std::abs(det) > 0.0)) continue;
      const double pn = (b1 * a22 - a12 * b2) / det;
      const double pt = (a11 * b2 - a21 * b1) / det;
      const double pr = s * mur * (pn + fa);
      if (consider(pn, pt, pr, true, false, false, Status::Roll)) return done();
    }
    // 3. slide at the bound, no rolling: P_t = s mu S, P_r from the rolling row.
    for (int s = -1; s <= 1; s += 2) {
      const double den = W.nn + W.nt * s * mu;
      if (!(std::abs(den) > 0.0) || !(W.rr > 0.0)) continue;
      const double pn = -(q[0] + W.nt * s * mu * fa) / den;
      const double pt = s * mu * (pn + fa);
      const double pr = -(q[2] + W.tr * pt) / W.rr;
      if (consider(pn, pt, pr, false, true, false, Status::Slide)) return done();
    }
    // 4. slide and roll at both bounds.
    for (int st = -1; st <= 1; st += 2) {
      for (int sr = -1; sr <= 1; sr += 2) {
        const double den = W.nn + W.nt * st * mu;
        if (!(std::abs(den) > 0.0)) continue;
        const double pn = -(q[0] + W.nt * st * mu * fa) / den;
        const double S = pn + fa;
        if (consider(pn, st * mu * S, sr * mur * S, false, false, false, Status::Slide))
          return done();
      }
    }
  } else {
    // 1. stick in (n, t).
    {
      const double det = W.nn * W.tt - W.nt * W.nt;
      if (std::abs(det) > 0.0) {
        const double pn = -(W.tt * q[0] - W.nt * q[1]) / det;
        const double pt = -(W.nn * q[1] - W.nt * q[0]) / det;
        if (consider(pn, pt, 0.0, true, true, false, Status::Stick)) return done();
      }
    }
    // 2. slide at the bound.
    for (int s = -1; s <= 1; s += 2) {
      const double den = W.nn + W.nt * s * mu;
      if (!(std::abs(den) > 0.0)) continue;
      const double pn = -(q[0] + W.nt * s * mu * fa) / den;
      if (consider(pn, s * mu * (pn + fa), 0.0, false, true, false, Status::Slide)) return done();
    }
  }
  // Open: S = 0 (bonded: full tension f_a).
  if (consider(-fa, 0.0, 0.0, true, true, true, Status::Open)) return done();
  // No case passed the tolerance (round-off): the least violating one.
  return done();
}

}  // namespace cemcd::detail
