// Checks of a case against the machine and against the first step's
// arithmetic, made before any work (docs/reliability.md): a case that would
// run out of memory or miss its contacts fails in a second with one line
// naming the key, not minutes later with std::bad_alloc.
//  - memory: an estimate of a run's peak (disks, neighbour pairs at the
//    densest packing, cell grid, checkpoint encoding), refused above the
//    machine's memory (physical, or the cgroup's limit if lower);
//  - time step: no disk may move more than the smallest radius in the first
//    step at its initial speed and acceleration (gravity, its load).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cemcd/sample.hpp"
#include "cemcd/state.hpp"
#include "cemcd/types.hpp"

namespace cemcd::cli {

// The radii of a case's disks, as the estimate needs them.
struct RadiusStats {
  std::uint64_t n = 0;
  double r_min = 0.0, r_max = 0.0;  // m
  double r_mean = 0.0;              // m
  double r2_mean = 0.0;             // mean of r^2, m^2
};
RadiusStats radius_stats(const SampleDef& sample);
RadiusStats radius_stats(const std::vector<DiskDef>& disks);

// Peak bytes of `cemcd run` on such disks (measured per disk and per pair,
// tests/cli/test_case_limits.cpp keeps it within a factor 2 of the real peak).
struct MemoryEstimate {
  double pairs_per_disk = 0.0;  // neighbour pairs within the detection margin, at an area fraction of 0.9
  double bytes = 0.0;
};
inline constexpr double kBytesPerDisk = 1000.0;
inline constexpr double kBytesPerPair = 400.0;
MemoryEstimate estimate_memory(const RadiusStats& radii, const StepSettings& step, const BondKinetics& kinetics);

// Physical memory, or the cgroup's memory limit if lower; 0 if unknown.
std::uint64_t machine_memory_bytes();

// Throws InputError naming `count_key` (e.g. "sample.n") or
// "solver.verlet_margin", with the estimate and the machine's memory, when
// the estimate exceeds `available_bytes` (0: unknown, nothing checked).
void check_memory(const RadiusStats& radii, const StepSettings& step, const BondKinetics& kinetics,
                  const std::string& count_key, std::uint64_t available_bytes);

// One disk at the start of a run, as the time-step check needs it.
struct StartingDisk {
  std::int32_t id = 0;       // case-file id
  double r = 0.0;            // m
  Vec2 v;                    // m/s
  double load_accel = 0.0;   // |external force| / m, m/s^2
  bool free = true;          // not fixed
};
std::vector<StartingDisk> starting_disks(const std::vector<DiskDef>& disks, double density);
std::vector<StartingDisk> starting_disks(const WorldState& state);

// Throws InputError naming `dt_key` when some free disk would move more than
// the smallest radius in one step of `dt_s` (at its speed, with gravity and
// its load), with the largest dt that passes.
void check_first_step(const std::vector<StartingDisk>& disks, Vec2 gravity, double dt_s, const std::string& dt_key);

}  // namespace cemcd::cli
