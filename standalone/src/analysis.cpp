#include "cemcd/analysis.hpp"

#include <algorithm>
#include <cmath>

#include "geometry.hpp"

namespace cemcd {

double disk_area_in_slab(double yc, double r, double a, double b) {
  // Area of the part of a disk of radius r below height h (relative to yc).
  auto below = [r](double h) {
    if (h <= -r) return 0.0;
    if (h >= r) return M_PI * r * r;
    return r * r * std::acos(-h / r) + h * std::sqrt(r * r - h * h);
  };
  return std::max(0.0, below(b - yc) - below(a - yc));
}

std::vector<Layer> layer_profile(const World& world, const StageProgress& shear, double layer_height) {
  const WorldState& s = world.state();
  const Disks& d = s.disks;
  const double y0 = s.bottom.y, y1 = s.top.y;
  const int n = std::max(1, static_cast<int>(std::ceil((y1 - y0) / layer_height - 1e-9)));
  const double h = (y1 - y0) / n;
  std::vector<Layer> L(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    L[k].y_lo = y0 + k * h;
    L[k].y_hi = y0 + (k + 1) * h;
    L[k].volume = s.width * h;
  }
  auto layer_of = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - y0) / h)), 0, n - 1); };
  for (std::size_t k = 0; k < d.size(); ++k) {
    const int id = d.id[k];
    Layer& l = L[layer_of(d.y[k])];
    ++l.n_disks;
    if (static_cast<std::size_t>(id) < shear.x_start.size()) l.mean_dx += d.x[k] - shear.x_start[id];
    const int lo = layer_of(d.y[k] - d.r[k]), hi = layer_of(d.y[k] + d.r[k]);
    for (int q = lo; q <= hi; ++q) L[q].solid_area += disk_area_in_slab(d.y[k], d.r[k], L[q].y_lo, L[q].y_hi);
  }
  for (Layer& l : L)
    if (l.n_disks) l.mean_dx /= l.n_disks;
  for (const ContactView& c : world.contacts()) {
    Layer& l = L[layer_of(c.point.y)];
    ++l.n_contacts;
    if (c.bonded) ++l.n_bonded;
  }
  return L;
}

Band find_band(const std::vector<Layer>& layers, double x_wall) {
  Band b;
  if (layers.empty() || !(std::abs(x_wall) > 0.0)) return b;
  // Profile through the layer centres, pinned to 0 at the bottom wall and 1 at the top.
  std::vector<double> y{layers.front().y_lo}, u{0.0};
  for (const Layer& l : layers) {
    if (l.n_disks == 0) continue;
    y.push_back(0.5 * (l.y_lo + l.y_hi));
    u.push_back(l.mean_dx / x_wall);
  }
  y.push_back(layers.back().y_hi);
  u.push_back(1.0);
  auto first_reach = [&](double level) {
    for (std::size_t k = 1; k < y.size(); ++k) {
      if (u[k] >= level) {
        const double du = u[k] - u[k - 1];
        const double f = du > 0.0 ? (level - u[k - 1]) / du : 1.0;
        return y[k - 1] + std::clamp(f, 0.0, 1.0) * (y[k] - y[k - 1]);
      }
    }
    return y.back();
  };
  const double y10 = first_reach(0.1), y90 = std::max(first_reach(0.9), y10);
  b.thickness = (y90 - y10) / 0.8;
  const double mid = 0.5 * (y10 + y90);
  b.y_lo = std::max(layers.front().y_lo, mid - 0.5 * b.thickness);
  b.y_hi = std::min(layers.back().y_hi, mid + 0.5 * b.thickness);
  b.thickness = std::min(b.thickness, layers.back().y_hi - layers.front().y_lo);
  b.valid = true;
  return b;
}

SlabStats slab_stats(const std::vector<Layer>& layers, double y_lo, double y_hi) {
  double vol = 0.0, solid = 0.0, contacts = 0.0, bonded = 0.0;
  for (const Layer& l : layers) {
    const double ov = std::min(l.y_hi, y_hi) - std::max(l.y_lo, y_lo);
    if (ov <= 0.0) continue;
    const double w = ov / (l.y_hi - l.y_lo);
    vol += w * l.volume;
    solid += w * l.solid_area;
    contacts += w * l.n_contacts;
    bonded += w * l.n_bonded;
  }
  SlabStats st;
  st.void_ratio = solid > 0.0 ? vol / solid - 1.0 : 0.0;
  st.kappa = contacts > 0.0 ? bonded / contacts : 0.0;
  return st;
}

YieldPoint find_yield(const std::vector<ShearSample>& h, double window) {
  YieldPoint y;
  if (h.size() < 2) return y;
  std::size_t largest = 0;
  for (std::size_t k = 1; k < h.size(); ++k)
    if (h[k].q_star > h[largest].q_star) largest = k;
  y.max_q_star = h[largest].q_star;
  y.max_eps_q = h[largest].eps_q;
  y.max_gamma = h[largest].gamma;
  // The first running maximum that the next window of eps_q does not exceed
  // (the largest q* qualifies, so there is always one). A row one window
  // later counts as inside it, whatever the rounding of the difference.
  std::size_t peak = largest;
  double best = -INFINITY;
  const double reach = window * (1.0 + 1e-9);
  for (std::size_t k = 0; k < h.size(); ++k) {
    if (!(h[k].q_star >= best)) continue;
    best = h[k].q_star;
    bool exceeded = false;
    for (std::size_t j = k + 1; j < h.size() && h[j].eps_q - h[k].eps_q <= reach; ++j)
      if (h[j].q_star > h[k].q_star) {
        exceeded = true;
        break;
      }
    if (!exceeded) {
      peak = k;
      break;
    }
  }
  y.found = true;
  y.q_star = h[peak].q_star;
  y.p_star = h[peak].p_star;
  y.eps_q = h[peak].eps_q;
  y.eps_p = h[peak].eps_p;
  y.gamma = h[peak].gamma;
  std::size_t end = peak;
  while (end + 1 < h.size() && h[end].eps_q - h[peak].eps_q < window) ++end;
  if (end == peak && peak > 0) {
    // Peak at the end of the record: the increment leading to it.
    y.d_eps_p = h[peak].eps_p - h[peak - 1].eps_p;
    y.d_eps_q = h[peak].eps_q - h[peak - 1].eps_q;
  } else {
    y.d_eps_p = h[end].eps_p - h[peak].eps_p;
    y.d_eps_q = h[end].eps_q - h[peak].eps_q;
  }
  // Soil mechanics: eps_p > 0 is contraction; dilatancy angle positive for dilation.
  if (std::abs(y.d_eps_q) > 0.0)
    y.psi_deg = std::asin(std::clamp(-y.d_eps_p / y.d_eps_q, -1.0, 1.0)) * 180.0 / M_PI;
  return y;
}

namespace {

// Second-order fabric of a set of normals from its sums of nx^2, nx ny, ny^2.
void finish_fabric(FabricPart& f, double xx, double xy, double yy) {
  if (f.n == 0) return;
  xx /= f.n;
  xy /= f.n;
  yy /= f.n;
  f.anisotropy = 4.0 * std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);  // 2 (F_1 - F_2)
  double dir = 0.5 * std::atan2(2.0 * xy, xx - yy) * 180.0 / M_PI;
  if (dir < 0.0) dir += 180.0;
  f.direction_deg = dir;
}

}  // namespace

Fabric contact_fabric(const World& world, int sectors) {
  Fabric f;
  f.sectors = std::max(1, sectors);
  for (FabricPart* part : {&f.bonded, &f.unbonded, &f.all}) part->counts.assign(f.sectors, 0);
  double sums[3][3] = {};  // bonded, unbonded, all: xx, xy, yy
  for (const ContactView& c : world.contacts()) {
    if (c.j < 0) continue;  // disk-wall contacts are the walls' orientation, not the packing's
    double deg = std::atan2(c.n.y, c.n.x) * 180.0 / M_PI;
    if (deg < 0.0) deg += 180.0;
    if (deg >= 180.0) deg -= 180.0;
    const int k = std::clamp(static_cast<int>(deg / 180.0 * f.sectors), 0, f.sectors - 1);
    const int side = c.bonded ? 0 : 1;
    FabricPart& part = c.bonded ? f.bonded : f.unbonded;
    ++part.counts[k];
    ++part.n;
    ++f.all.counts[k];
    ++f.all.n;
    for (int s : {side, 2}) {
      sums[s][0] += c.n.x * c.n.x;
      sums[s][1] += c.n.x * c.n.y;
      sums[s][2] += c.n.y * c.n.y;
    }
  }
  finish_fabric(f.bonded, sums[0][0], sums[0][1], sums[0][2]);
  finish_fabric(f.unbonded, sums[1][0], sums[1][1], sums[1][2]);
  finish_fabric(f.all, sums[2][0], sums[2][1], sums[2][2]);
  return f;
}

SteadyState steady_state(const std::vector<ShearSample>& h, double gamma_from) {
  SteadyState s;
  double sq = 0.0, sp = 0.0, sq2 = 0.0;
  for (const ShearSample& r : h) {
    if (r.gamma < gamma_from) continue;
    sq += r.q_star;
    sp += r.p_star;
    sq2 += r.q_star * r.q_star;
    ++s.samples;
  }
  if (s.samples == 0) return s;
  s.found = true;
  s.q_star = sq / s.samples;
  s.p_star = sp / s.samples;
  s.ratio = s.p_star != 0.0 ? s.q_star / s.p_star : 0.0;
  s.q_star_std = std::sqrt(std::max(0.0, sq2 / s.samples - s.q_star * s.q_star));
  return s;
}

}  // namespace cemcd
