#include "extrapolate.hpp"

#include <algorithm>
#include <cmath>

namespace cemcd::detail {
namespace {

// The admissible set of contact k: P_n + f_a dt >= 0, |P_t| <= mu S, |P_r| <= mu_r l S.
struct Cone {
  double mu, mur, fa;  // -, m, N s/m (f_a dt)
};

Cone cone_of(const Contact& t, const Constraint& c, const SolveLaws& L) {
  const int b = t.bonded != 0;
  return {L.mu_s[b], L.mu_r[b] * c.l, b ? L.h * c.l * L.sigma_a * L.dt : 0.0};
}

void gather(const std::vector<Contact>& contacts, double* x) {
  for (std::size_t k = 0; k < contacts.size(); ++k)
    for (int q = 0; q < 3; ++q) x[3 * k + q] = contacts[k].impulse[q];
}

}  // namespace

void drift_begin(DriftState& st, std::size_t n_contacts) {
  st.x.resize(3 * n_contacts);
  st.d_prev.resize(3 * n_contacts);
  st.moves = 0;
  st.sweeps_skipped = 0.0;
}

void move_along(std::vector<Contact>& contacts, const std::vector<Constraint>& cs, const SolveLaws& L,
                const double* d, double alpha) {
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Constraint& c = cs[k];
    if (c.a < 0) continue;
    const Cone cone = cone_of(contacts[k], c, L);
    double* P = contacts[k].impulse;
    for (int q = 0; q < 3; ++q) P[q] += alpha * d[3 * k + q];
    P[0] = std::max(P[0], -cone.fa);
    const double S = P[0] + cone.fa;
    P[1] = std::clamp(P[1], -cone.mu * S, cone.mu * S);
    P[2] = std::clamp(P[2], -cone.mur * S, cone.mur * S);
  }
}

bool follow_drift(DriftState& st, int sweep, std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                  const SolveLaws& L, double alpha_max) {
  const int phase = sweep % kDriftPeriod;
  if (phase == kDriftPeriod - 2) {  // before the first measured sweep
    gather(contacts, st.x.data());
    return false;
  }
  if (phase == kDriftPeriod - 1) {  // the first measured sweep: d_prev
    for (std::size_t k = 0; k < contacts.size(); ++k)
      for (int q = 0; q < 3; ++q) {
        const double p = contacts[k].impulse[q];
        st.d_prev[3 * k + q] = p - st.x[3 * k + q];
        st.x[3 * k + q] = p;
      }
    return false;
  }
  if (phase != 0) return false;
  // The second measured sweep: d (kept in x), compared with d_prev.
  double dd = 0.0, dp = 0.0, pp = 0.0;
  for (std::size_t k = 0; k < contacts.size(); ++k)
    for (int q = 0; q < 3; ++q) {
      const double dq = contacts[k].impulse[q] - st.x[3 * k + q];
      const double pq = st.d_prev[3 * k + q];
      dd += dq * dq;
      dp += dq * pq;
      pp += pq * pq;
      st.x[3 * k + q] = dq;
    }
  if (!(dd > 0.0) || !(dp > kDriftCosine * std::sqrt(dd * pp))) return false;
  // The rest of a geometric series d (rho + rho^2 + ...) = d rho / (1 - rho)
  // (Aitken): a linear mode converging at rate rho is moved to its limit, a
  // translation (rho >= 1) by alpha_max.
  const double rho = dp / pp;
  const double aitken = rho < 1.0 ? rho / (1.0 - rho) : alpha_max;
  const double alpha = std::min(alpha_max, aitken);
  if (!(alpha > 1.0)) return false;  // not worth a rebuild of the velocities
  move_along(contacts, cs, L, st.x.data(), alpha);
  ++st.moves;
  st.sweeps_skipped += alpha;
  return true;
}

}  // namespace cemcd::detail
