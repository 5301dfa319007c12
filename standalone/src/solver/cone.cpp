// The projection onto a contact's cohesive cone (cone.hpp).
#include "cone.hpp"

#include <cmath>

namespace cemcd::detail {
namespace {

// Euclidean projection of (s, t) onto the wedge |t| <= a s.
void project_wedge(double& s, double& t, double a) {
  if (std::abs(t) <= a * s) return;
  if (s + a * std::abs(t) <= 0.0) {
    s = t = 0.0;
    return;
  }
  const double sg = t < 0.0 ? -1.0 : 1.0;
  const double lam = (s + a * std::abs(t)) / (1.0 + a * a);
  s = lam;
  t = sg * a * lam;
}

// Euclidean projection of (s, t, r) onto the pyramid |t| <= a s, |r| <= b s:
// the nearest of the candidates on the faces it violates, their edge and the apex.
void project_pyramid(double& s, double& t, double& r, double a, double b) {
  const bool out_t = std::abs(t) > a * s, out_r = std::abs(r) > b * s;
  if (!out_t && !out_r) return;
  const double st = t < 0.0 ? -1.0 : 1.0, sr = r < 0.0 ? -1.0 : 1.0;
  double best[3] = {0.0, 0.0, 0.0};
  double best_d = s * s + t * t + r * r;
  auto consider = [&](double ps, double pt, double pr) {
    const double d = (s - ps) * (s - ps) + (t - pt) * (t - pt) + (r - pr) * (r - pr);
    if (d < best_d) {
      best_d = d;
      best[0] = ps;
      best[1] = pt;
      best[2] = pr;
    }
  };
  if (out_t) {
    const double lam = (s + a * std::abs(t)) / (1.0 + a * a);
    if (lam >= 0.0 && std::abs(r) <= b * lam) consider(lam, st * a * lam, r);
  }
  if (out_r) {
    const double lam = (s + b * std::abs(r)) / (1.0 + b * b);
    if (lam >= 0.0 && std::abs(t) <= a * lam) consider(lam, t, sr * b * lam);
  }
  const double lam = (s + a * std::abs(t) + b * std::abs(r)) / (1.0 + a * a + b * b);
  if (lam > 0.0) consider(lam, st * a * lam, sr * b * lam);
  s = best[0];
  t = best[1];
  r = best[2];
}

}  // namespace

ConeMetric cone_metric(const double R[3], double fa, double mu, double mur, bool roll) {
  // In the scaled coordinates sqrt(R) x the metric is Euclidean and the cone's slopes scale.
  ConeMetric c;
  c.fa = fa;
  c.roll = roll;
  c.gn = std::sqrt(R[0]);
  c.gt = std::sqrt(R[1]);
  c.gr = roll ? std::sqrt(R[2]) : 1.0;
  c.a = mu * c.gt / c.gn;
  c.b = roll ? mur * c.gr / c.gn : 0.0;
  return c;
}

void project_cone(double x[3], const ConeMetric& c) {
  double s = c.gn * (x[0] + c.fa), t = c.gt * x[1];
  if (!c.roll) x[2] = 0.0;
  if (std::abs(t) <= c.a * s && (!c.roll || std::abs(c.gr * x[2]) <= c.b * s)) return;  // inside
  if (!c.roll) {
    project_wedge(s, t, c.a);
    x[0] = s / c.gn - c.fa;
    x[1] = t / c.gt;
    x[2] = 0.0;
    return;
  }
  double r = c.gr * x[2];
  project_pyramid(s, t, r, c.a, c.b);
  x[0] = s / c.gn - c.fa;
  x[1] = t / c.gt;
  x[2] = r / c.gr;
}

void project_cone(double x[3], const double R[3], double fa, double mu, double mur, bool roll) {
  project_cone(x, cone_metric(R, fa, mu, mur, roll));
}

}  // namespace cemcd::detail
