#include "extrapolate.hpp"

#include <algorithm>
#include <array>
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

// Contact index ranges to work on: the parts' ranges of a split (parts.hpp),
// or the whole list. Every pass below is per contact except the three dot
// products, which are summed per range and then range by range: the same
// bits on any number of threads for a given split.
struct Ranges {
  std::vector<std::size_t> bounds;
  int n() const { return static_cast<int>(bounds.size()) - 1; }
};
Ranges ranges_of(const Parts* parts, std::size_t n_contacts) {
  Ranges r;
  if (parts != nullptr && parts->n >= 2) {
    r.bounds = parts->begin;
  } else {
    r.bounds = {0, n_contacts};
  }
  return r;
}

// f(g, begin, end) for each range, side by side on threads when there are several.
template <class F>
void for_each_range(const Ranges& R, F&& f) {
#pragma omp parallel for num_threads(R.n()) schedule(static, 1) if (R.n() > 1)
  for (int g = 0; g < R.n(); ++g) f(g, R.bounds[g], R.bounds[g + 1]);
}

}  // namespace

void drift_begin(DriftState& st, std::size_t n_contacts) {
  st.x.resize(3 * n_contacts);
  st.d_prev.resize(3 * n_contacts);
  st.moves = 0;
  st.sweeps_skipped = 0.0;
}

namespace {

void move_range(std::vector<Contact>& contacts, const std::vector<Constraint>& cs, const SolveLaws& L,
                const double* d, double alpha, std::size_t b, std::size_t e) {
  for (std::size_t k = b; k < e; ++k) {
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

}  // namespace

void move_along(std::vector<Contact>& contacts, const std::vector<Constraint>& cs, const SolveLaws& L,
                const double* d, double alpha, const Parts* parts) {
  const Ranges R = ranges_of(parts, cs.size());
  for_each_range(R, [&](int, std::size_t b, std::size_t e) { move_range(contacts, cs, L, d, alpha, b, e); });
}

bool follow_drift(DriftState& st, int sweep, std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                  const SolveLaws& L, double alpha_max, const Parts* parts) {
  const int phase = sweep % kDriftPeriod;
  if (phase != kDriftPeriod - 2 && phase != kDriftPeriod - 1 && phase != 0) return false;
  const Ranges R = ranges_of(parts, contacts.size());
  const int n = R.n();
  double* x = st.x.data();
  double* d_prev = st.d_prev.data();
  if (phase == kDriftPeriod - 2) {  // before the first measured sweep
    for_each_range(R, [&](int, std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k)
        for (int q = 0; q < 3; ++q) x[3 * k + q] = contacts[k].impulse[q];
    });
    return false;
  }
  if (phase == kDriftPeriod - 1) {  // the first measured sweep: d_prev
    for_each_range(R, [&](int, std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k)
        for (int q = 0; q < 3; ++q) {
          const double p = contacts[k].impulse[q];
          d_prev[3 * k + q] = p - x[3 * k + q];
          x[3 * k + q] = p;
        }
    });
    return false;
  }
  // The second measured sweep: d (kept in x), compared with d_prev.
  std::vector<std::array<double, 3>> sums(static_cast<std::size_t>(n), {0.0, 0.0, 0.0});
  for_each_range(R, [&](int g, std::size_t b, std::size_t e) {
    double dd = 0.0, dp = 0.0, pp = 0.0;
    for (std::size_t k = b; k < e; ++k)
      for (int q = 0; q < 3; ++q) {
        const double dq = contacts[k].impulse[q] - x[3 * k + q];
        const double pq = d_prev[3 * k + q];
        dd += dq * dq;
        dp += dq * pq;
        pp += pq * pq;
        x[3 * k + q] = dq;
      }
    sums[g] = {dd, dp, pp};
  });
  double dd = sums[0][0], dp = sums[0][1], pp = sums[0][2];
  for (int g = 1; g < n; ++g) {
    dd += sums[g][0];
    dp += sums[g][1];
    pp += sums[g][2];
  }
  if (!(dd > 0.0) || !(dp > kDriftCosine * std::sqrt(dd * pp))) return false;
  // The rest of a geometric series d (rho + rho^2 + ...) = d rho / (1 - rho)
  // (Aitken): a linear mode converging at rate rho is moved to its limit, a
  // translation (rho >= 1) by alpha_max.
  const double rho = dp / pp;
  const double aitken = rho < 1.0 ? rho / (1.0 - rho) : alpha_max;
  const double alpha = std::min(alpha_max, aitken);
  if (!(alpha > 1.0)) return false;  // not worth a rebuild of the velocities
  move_along(contacts, cs, L, st.x.data(), alpha, parts);
  ++st.moves;
  st.sweeps_skipped += alpha;
  return true;
}

}  // namespace cemcd::detail
