#include "cemcd/measure.hpp"

#include <cmath>

#include "geometry.hpp"

namespace cemcd {
namespace {

bool in_slab(const std::optional<Slab>& slab, double y) {
  return !slab || (y >= slab->y_lo && y < slab->y_hi);
}

}  // namespace

Stress2 stress_tensor(const World& world, double volume, std::optional<Slab> slab) {
  const WorldState& s = world.state();
  const Disks& d = s.disks;
  const double dt = s.step.dt;
  Stress2 out;
  if (!(volume > 0.0)) return out;
  auto add = [&](double fx, double fy, double rx, double ry) {
    // -(f on p) (x) r: compression positive
    out.xx -= fx * rx;
    out.xy -= fx * ry;
    out.yx -= fy * rx;
    out.yy -= fy * ry;
  };
  for (const Contact& c : s.contacts) {
    if (c.impulse[0] == 0.0 && c.impulse[1] == 0.0) continue;
    const detail::PairGeometry g = detail::pair_geometry(s, c);
    // Force on j: fn n + ft t (t = perp n); on i the opposite.
    const double fx = (c.impulse[0] * g.nx - c.impulse[1] * g.ny) / dt;
    const double fy = (c.impulse[0] * g.ny + c.impulse[1] * g.nx) / dt;
    const double reach = g.ri + 0.5 * g.gap;  // contact point in the middle of the gap
    if (in_slab(slab, d.y[c.i])) add(-fx, -fy, reach * g.nx, reach * g.ny);
    if (c.j >= 0 && in_slab(slab, d.y[c.j])) {
      const double rj = g.rj + 0.5 * g.gap;
      add(fx, fy, -rj * g.nx, -rj * g.ny);
    }
  }
  const double iv = 1.0 / volume;
  out.xx *= iv;
  out.xy *= iv;
  out.yx *= iv;
  out.yy *= iv;
  return out;
}

Principal principal(const Stress2& s) {
  const double sxy = 0.5 * (s.xy + s.yx);
  const double c = 0.5 * (s.xx + s.yy);
  const double rad = std::hypot(0.5 * (s.xx - s.yy), sxy);
  Principal p;
  p.s1 = c + rad;
  p.s3 = c - rad;
  p.angle = 0.5 * std::atan2(2.0 * sxy, s.xx - s.yy);
  return p;
}

double p_star(const Principal& p, double scale) { return (p.s1 + p.s3) / (2.0 * scale); }
double q_star(const Principal& p, double scale) { return (p.s1 - p.s3) / (2.0 * scale); }

std::optional<double> sample_volume(const World& world) {
  const WorldState& s = world.state();
  if (!s.periodic || !s.bottom.present || !s.top.present) return std::nullopt;
  return s.width * (s.top.y - s.bottom.y);
}

double solid_area(const World& world, std::optional<Slab> slab) {
  const Disks& d = world.state().disks;
  double a = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k)
    if (in_slab(slab, d.y[k])) a += M_PI * d.r[k] * d.r[k];
  return a;
}

double void_ratio(double volume, double solid) { return solid > 0.0 ? volume / solid - 1.0 : 0.0; }

ContactCounts count_contacts(const World& world, std::optional<Slab> slab) {
  const WorldState& s = world.state();
  const Disks& d = s.disks;
  ContactCounts cc;
  std::vector<std::uint8_t> touched(d.size(), 0);
  for (const Contact& c : s.contacts) {
    const detail::PairGeometry g = detail::pair_geometry(s, c);
    const bool loaded = c.impulse[0] != 0.0 || c.impulse[1] != 0.0 || c.impulse[2] != 0.0;
    if (!(c.bonded || loaded || g.gap <= 1e-9 * g.l)) continue;  // as World::contacts()
    // In a slab, a contact counts by its contact point's height.
    const double yc = d.y[c.i] + (g.ri + 0.5 * g.gap) * g.ny;
    if (!in_slab(slab, yc)) continue;
    ++cc.contacts;
    if (c.bonded) ++cc.bonded;
    if (c.j >= 0) {
      ++cc.disk_contacts;
      touched[c.i] = touched[c.j] = 1;
    }
  }
  int n_touched = 0;
  for (auto t : touched) n_touched += t;
  cc.coordination = n_touched ? 2.0 * cc.disk_contacts / n_touched : 0.0;
  cc.kappa = cc.contacts ? static_cast<double>(cc.bonded) / cc.contacts : 0.0;
  return cc;
}

std::optional<SampleStress> sample_stress(const World& world, double stress_scale_pa) {
  const std::optional<double> volume = sample_volume(world);
  if (!volume) return std::nullopt;
  SampleStress out;
  out.sigma = stress_tensor(world, *volume);
  out.void_ratio = void_ratio(*volume, solid_area(world));
  if (stress_scale_pa > 0.0) {
    const Principal pr = principal(out.sigma);
    out.p_star = p_star(pr, stress_scale_pa);
    out.q_star = q_star(pr, stress_scale_pa);
  }
  return out;
}

WallStrain wall_strain(double y_wall_m, double y_wall0_m, double x_wall_m) {
  WallStrain e;
  const double eps_xx = 0.0;
  e.eps_yy = -(y_wall_m - y_wall0_m) / y_wall0_m;
  e.gamma = x_wall_m / y_wall_m;
  const double centre = 0.5 * (eps_xx + e.eps_yy);
  const double radius = std::hypot(0.5 * (eps_xx - e.eps_yy), 0.5 * e.gamma);
  const double eps_1 = centre + radius;
  const double eps_3 = centre - radius;
  e.eps_p = eps_1 + eps_3;
  e.eps_q = eps_1 - eps_3;
  return e;
}

std::optional<double> sample_height(const World& world) {
  const WorldState& s = world.state();
  if (!s.bottom.present || !s.top.present) return std::nullopt;
  return s.top.y - s.bottom.y;
}

std::optional<double> wall_sigma(const World& world) {
  const WorldState& s = world.state();
  if (!s.top.present || s.top.mode != WallMode::Stress) return std::nullopt;
  return s.top.sigma;
}

std::optional<double> inertia_number(double v_wall, double height, double d_mean, double sigma, double rho) {
  if (sigma == 0.0 || !(height > 0.0) || !(rho > 0.0)) return std::nullopt;
  return std::abs(v_wall) / height * d_mean / std::sqrt(std::abs(sigma) / rho);
}

std::optional<TopWallReading> read_top_wall(const World& world, double x_shift0_m, std::optional<double> y_wall0_m,
                                            double stress_scale_pa, double d_mean_m) {
  const WorldState& s = world.state();
  if (!s.top.present) return std::nullopt;
  TopWallReading w;
  w.x_wall_m = s.top.x_shift - x_shift0_m;
  w.v_wall_m_s = s.disks.solver[s.disks.size() + 1].vx;  // the top wall's solver body
  const std::optional<double> height = sample_height(world);
  if (const std::optional<double> sigma = wall_sigma(world)) {
    if (stress_scale_pa > 0.0) w.sigma_star = *sigma / stress_scale_pa;
    if (height) w.inertia_number = inertia_number(w.v_wall_m_s, *height, d_mean_m, *sigma, s.density);
  }
  if (height && y_wall0_m) {
    w.y_wall_m = *height;
    w.strain = wall_strain(*height, *y_wall0_m, w.x_wall_m);
  }
  return w;
}

}  // namespace cemcd
