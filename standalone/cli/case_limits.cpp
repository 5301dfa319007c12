#include "case_limits.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <fmt/format.h>

namespace cemcd::cli {
namespace {

constexpr double kAreaFraction = 0.9;  // about the densest disordered packing of disks (hexagonal: 0.907)

std::string bytes_text(double b) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (b >= 1024.0 && u < 6) {
    b /= 1024.0;
    ++u;
  }
  return fmt::format("{:.1f} {}", b, units[u]);
}

// A cgroup limit file: a number of bytes, or "max" / missing (no limit).
std::uint64_t cgroup_limit(const char* path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    return std::numeric_limits<std::uint64_t>::max();
  return std::stoull(text);
}

// detect.cpp's detection_margin(): the Verlet margin, or twice the largest
// pair's creation gap if larger (m).
double detection_margin(const RadiusStats& r, const StepSettings& s, const BondKinetics& k) {
  return std::max(s.verlet_margin * 2.0 * r.r_min, 2.0 * k.delta_c * 2.0 * r.r_max);
}

}  // namespace

RadiusStats radius_stats(const SampleDef& sd) {
  RadiusStats r;
  r.n = sd.n > 0 ? static_cast<std::uint64_t>(sd.n) : 0;
  const double lo = 0.5 * sd.d_min * sd.d_mean, hi = 0.5 * sd.d_max * sd.d_mean;  // radii uniform in [lo, hi]
  r.r_min = lo;
  r.r_max = hi;
  r.r_mean = 0.5 * (lo + hi);
  r.r2_mean = (lo * lo + lo * hi + hi * hi) / 3.0;
  return r;
}

RadiusStats radius_stats(const std::vector<DiskDef>& disks) {
  RadiusStats r;
  r.n = disks.size();
  if (disks.empty()) return r;
  r.r_min = HUGE_VAL;
  for (const DiskDef& d : disks) {
    r.r_min = std::min(r.r_min, d.r);
    r.r_max = std::max(r.r_max, d.r);
    r.r_mean += d.r;
    r.r2_mean += d.r * d.r;
  }
  r.r_mean /= static_cast<double>(r.n);
  r.r2_mean /= static_cast<double>(r.n);
  return r;
}

MemoryEstimate estimate_memory(const RadiusStats& r, const StepSettings& s, const BondKinetics& k) {
  MemoryEstimate e;
  if (r.n == 0 || !(r.r2_mean > 0.0)) return e;
  // Disks whose centres lie within the reach 2 <r> + margin of a disk, at the
  // densest packing (number density 0.9 / (pi <r^2>)), each pair once, plus
  // one for the walls and the shells' disks of the larger sizes.
  const double reach = 2.0 * r.r_mean + detection_margin(r, s, k);
  e.pairs_per_disk = 0.5 * kAreaFraction * reach * reach / r.r2_mean + 1.0;
  e.bytes = static_cast<double>(r.n) * (kBytesPerDisk + e.pairs_per_disk * kBytesPerPair);
  return e;
}

std::uint64_t machine_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  std::uint64_t bytes = (pages > 0 && page > 0) ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page)
                                                : std::numeric_limits<std::uint64_t>::max();
  bytes = std::min({bytes, cgroup_limit("/sys/fs/cgroup/memory.max"),
                    cgroup_limit("/sys/fs/cgroup/memory/memory.limit_in_bytes")});
  return bytes == std::numeric_limits<std::uint64_t>::max() ? 0 : bytes;
}

void check_memory(const RadiusStats& radii, const StepSettings& step, const BondKinetics& kinetics,
                  const std::string& count_key, std::uint64_t available) {
  if (available == 0) return;
  const MemoryEstimate e = estimate_memory(radii, step, kinetics);
  const auto limit = static_cast<double>(available);
  if (e.bytes <= limit || std::isnan(e.bytes)) return;  // NaN: radii out of range, which the World's check names
  const std::string how = fmt::format("estimate: {:.0f} B per disk and {:.0f} B per neighbour pair, {:.3g} pairs per "
                                      "disk at the densest packing",
                                      kBytesPerDisk, kBytesPerPair, e.pairs_per_disk);
  // The margin is to blame when the disks alone (at the default margin) would fit.
  StepSettings default_margin = step;
  default_margin.verlet_margin = StepSettings{}.verlet_margin;
  const MemoryEstimate usual = estimate_memory(radii, default_margin, kinetics);
  if (usual.bytes <= limit && step.verlet_margin > default_margin.verlet_margin)
    throw InputError("solver.verlet_margin",
                     fmt::format("got {}: the neighbour lists of {} disks would need about {} of memory ({}), more "
                                 "than this machine's {}; expected a smaller margin",
                                 step.verlet_margin, radii.n, bytes_text(e.bytes), how, bytes_text(limit)));
  const double per_disk = e.bytes / static_cast<double>(radii.n);
  throw InputError(count_key, fmt::format("{} disks would need about {} of memory ({}), more than this machine's "
                                          "{}; expected at most about {:.0f} disks here",
                                          radii.n, bytes_text(e.bytes), how, bytes_text(limit),
                                          std::floor(limit / per_disk)));
}

std::vector<StartingDisk> starting_disks(const std::vector<DiskDef>& disks, double density) {
  std::vector<StartingDisk> out;
  out.reserve(disks.size());
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const DiskDef& d = disks[k];
    const double m = density * M_PI * d.r * d.r;
    out.push_back({static_cast<std::int32_t>(k), d.r, {d.vx, d.vy}, std::hypot(d.fx, d.fy) / m, !d.fixed});
  }
  return out;
}

std::vector<StartingDisk> starting_disks(const WorldState& s) {
  const Disks& d = s.disks;
  std::vector<StartingDisk> out(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    const SolverBody& b = d.solver[k];
    out[k] = {d.id[k], d.r[k], {b.vx, b.vy}, 0.0, (d.flags[k] & (kFixed | kOnBottomWall | kOnTopWall)) == 0};
  }
  for (const ExternalLoad& l : d.loads) {
    const double m = s.density * M_PI * d.r[l.body] * d.r[l.body];
    out[static_cast<std::size_t>(l.body)].load_accel = std::hypot(l.fx, l.fy) / m;
  }
  return out;
}

void check_first_step(const std::vector<StartingDisk>& disks, Vec2 gravity, double dt, const std::string& dt_key) {
  if (disks.empty()) return;
  double r_min = HUGE_VAL;
  for (const StartingDisk& d : disks) r_min = std::min(r_min, d.r);
  const double g = std::hypot(gravity.x, gravity.y);
  double worst = 0.0, dt_max = HUGE_VAL;
  std::size_t worst_k = 0;
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const StartingDisk& d = disks[k];
    if (!d.free) continue;
    const double v = std::hypot(d.v.x, d.v.y), a = g + d.load_accel;
    if (!std::isfinite(a)) continue;  // a load that overflows: the World's check names it (disk[k].fx)
    const double travel = dt * (v + a * dt);  // m: the first step from its speed, accelerated all along
    if (travel > worst || !std::isfinite(travel)) {
      worst = travel;
      worst_k = k;
    }
    // The dt for which travel = r_min: a dt^2 + v dt - r_min = 0, in its stable form.
    const double root = 2.0 * r_min / (v + std::sqrt(v * v + 4.0 * a * r_min));
    dt_max = std::min(dt_max, root);
  }
  if (worst <= r_min) return;
  const StartingDisk& d = disks[worst_k];
  throw InputError(dt_key, fmt::format("got {} s, in which disk {} (speed {} m/s, acceleration {} m/s^2) would move "
                                       "{} m in the first step, more than the smallest radius ({} m): contacts "
                                       "would be missed; expected dt <= {:.3g} s",
                                       dt, d.id, std::hypot(d.v.x, d.v.y), g + d.load_accel, worst, r_min,
                                       dt_max));
}

}  // namespace cemcd::cli
