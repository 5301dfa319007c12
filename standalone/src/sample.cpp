#include "cemcd/sample.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace cemcd {

void generate_sample(const SampleDef& sd, WorldDef& def) {
  if (sd.n < 1) throw InputError("sample.n", "got " + std::to_string(sd.n) + ", expected at least 1 disk");
  constexpr int kMaxSampleDisks = 1 << 30;  // the core's 32-bit disk indices (world.cpp)
  if (sd.n > kMaxSampleDisks)
    throw InputError("sample.n", "got " + std::to_string(sd.n) + ", expected at most 2^30 disks (32-bit indices)");
  if (!(sd.d_mean > 0.0)) throw InputError("sample.d_mean", "expected a mean diameter > 0 m");
  if (!(sd.d_min > 0.0) || !(sd.d_max >= sd.d_min))
    throw InputError("sample.d_max", "expected 0 < d_min <= d_max (diameters / d_mean)");
  if (!(sd.spacing >= sd.d_max))
    throw InputError("sample.spacing", "expected a grid spacing >= d_max so that disks do not overlap");
  if (!(sd.v_max >= 0.0)) throw InputError("sample.v_max", "expected a speed >= 0 m/s");
  const int ncol = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(sd.n)) - 1e-9));
  const int nrow = static_cast<int>((static_cast<long>(sd.n) + ncol - 1) / ncol);
  const double a = sd.spacing * sd.d_mean;
  Random rng(sd.seed);
  // Random nodes: a Fisher-Yates shuffle of the node list, the first n kept.
  std::vector<int> node(static_cast<std::size_t>(ncol) * nrow);
  std::iota(node.begin(), node.end(), 0);
  for (std::size_t k = node.size(); k > 1; --k) {
    const std::size_t j = static_cast<std::size_t>(rng.next() % k);
    std::swap(node[k - 1], node[j]);
  }
  def.periodic_width = ncol * a;
  def.bottom_wall = 0.0;
  def.top_wall = nrow * a;
  def.disks.clear();
  def.disks.reserve(static_cast<std::size_t>(sd.n));
  double px = 0.0, py = 0.0, mass = 0.0;
  for (int k = 0; k < sd.n; ++k) {
    const int c = node[static_cast<std::size_t>(k)] % ncol, r = node[static_cast<std::size_t>(k)] / ncol;
    DiskDef d;
    d.x = (c + 0.5) * a;
    d.y = (r + 0.5) * a;
    const double diameter = sd.d_mean * (sd.d_min + (sd.d_max - sd.d_min) * rng.uniform());
    d.r = 0.5 * diameter;
    const double speed = sd.v_max * rng.uniform();
    const double dir = 2.0 * M_PI * rng.uniform();
    d.vx = speed * std::cos(dir);
    d.vy = speed * std::sin(dir);
    const double m = d.r * d.r;  // proportional to the mass
    px += m * d.vx;
    py += m * d.vy;
    mass += m;
    def.disks.push_back(d);
  }
  for (DiskDef& d : def.disks) {
    d.vx -= px / mass;
    d.vy -= py / mass;
  }
}

WorldDef lattice_packing(long n, unsigned seed) {
  const double a = 0.01;  // lattice spacing = mean diameter, m
  const long sites = static_cast<long>(std::ceil(static_cast<double>(n) / 0.85));
  const long ncol = std::max(8L, static_cast<long>(std::lround(std::sqrt(sites * std::sqrt(3.0) / 2.0))));
  const long nrow = (sites + ncol - 1) / ncol;
  const double dy = a * std::sqrt(3.0) / 2.0;
  std::vector<long> site(static_cast<std::size_t>(ncol * nrow));
  for (std::size_t k = 0; k < site.size(); ++k) site[k] = static_cast<long>(k);
  std::mt19937_64 rng(seed);
  std::shuffle(site.begin(), site.end(), rng);
  site.resize(static_cast<std::size_t>(n));
  std::sort(site.begin(), site.end());
  WorldDef def;
  def.periodic_width = ncol * a;
  def.bottom_wall = 0.0;
  def.top_wall = 0.5 * a + (nrow - 1) * dy + 0.5 * a;
  def.bonded_law = ContactLaw{0.1, 30e3, 0.3, 0.0167};
  def.unbonded_law = ContactLaw{0.0, 0.0, 0.3, 0.0};
  def.kinetics.creation = BondCreation::Touching;
  def.step.dt = 1e-3;
  def.solver.tol = 1e-4;
  def.solver.tol_max = 1e-2;
  def.solver.max_iter = 1000;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (long s : site) {
    const long row = s / ncol, col = s % ncol;
    DiskDef d;
    d.x = (col + 0.5 * (row % 2)) * a;
    d.y = 0.5 * a + row * dy;
    d.r = 0.5 * a * (1.0 - 0.002 * u(rng));
    def.disks.push_back(d);
  }
  return def;
}


}  // namespace cemcd
