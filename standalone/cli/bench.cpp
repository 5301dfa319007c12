// `cemcd bench`: times whole steps and NLGS sweeps on a generated dense,
// fully bonded packing (paper's initial law: h = 0.1, sigma_a = 30 kPa,
// mu_s = 0.3, mu_r = 0.0167), confined by a stress-controlled top wall.
// The packing: lattice_packing() (cemcd/sample.hpp), a dense, disordered, fully
// cemented sample that needs no simulation to build, at any N.
#include "bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include <time.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "cemcd/measure.hpp"
#include "cemcd/sample.hpp"
#include "cemcd/world.hpp"

namespace cemcd::cli {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of this process, s: on a shared machine the wall time also counts
// the time slices of other processes on the same core; this does not.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

long status_bytes(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::size_t n = std::char_traits<char>::length(key);
  while (std::getline(f, line)) {
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(n)) * 1024;
  }
  return 0;
}
long peak_rss_bytes() { return status_bytes("VmHWM:"); }
long rss_bytes() { return status_bytes("VmRSS:"); }

// Resets the peak RSS to the present RSS (Linux: "5" > /proc/self/clear_refs),
// so that the peak of the stepping can be told from that of the construction
// (the case definition and the overlap check exist only then). False if the
// kernel refuses it.
bool reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  if (!f) return false;
  f << "5";
  f.close();
  return !f.fail();
}

}  // namespace

int run_bench(const BenchOptions& o) {
  if (o.disks < 16) {
    std::fprintf(stderr, "cemcd: error: --disks: got %ld, expected at least 16\n", o.disks);
    return 2;
  }
  if (!solver_bounds::threads.contains(o.threads)) {
    std::fprintf(stderr, "cemcd: error: --threads: got %d, expected a number of NLGS threads %s\n", o.threads,
                 solver_bounds::threads.text().c_str());
    return 2;
  }
  if (o.steps < 1 || o.sweeps < 0) {
    std::fprintf(stderr, "cemcd: error: --steps must be >= 1 and --sweeps >= 0\n");
    return 2;
  }
  auto t0 = std::chrono::steady_clock::now();
  WorldDef def = lattice_packing(o.disks, o.seed);
  def.solver.threads = o.threads;
  World world(def);
  const double build_s = seconds_since(t0);
  const long build_peak = peak_rss_bytes();
  const bool peak_reset = reset_peak_rss();
  world.set_top_wall_stress(0.1 * 3000.0);  // sigma* = 0.1
  world.step();                             // a first solve: realistic warm start from here

  // Whole steps: detection + solve (to tolerance) + integration + bonds.
  long iterations = 0;
  t0 = std::chrono::steady_clock::now();
  double c0 = cpu_seconds();
  for (int k = 0; k < o.steps; ++k) iterations += world.step().iterations;
  const double step_s = seconds_since(t0) / o.steps;
  const double step_cpu_s = (cpu_seconds() - c0) / o.steps;
  const long step_peak = peak_rss_bytes();  // before the kernel timing (which saves a copy of the impulses)

  // The kernel: NLGS sweeps over the prepared constraint arrays.
  const int sweeps = o.sweeps > 0 ? o.sweeps : 100;
  // benchmark_sweeps() prepares the constraints, warm starts, sweeps and
  // restores the state: its cost without sweeps is timed first and taken
  // off, so that the figure is the sweeps' alone (at 1e6 disks and 20
  // sweeps the setup is a sizeable part of the call).
  t0 = std::chrono::steady_clock::now();
  c0 = cpu_seconds();
  world.benchmark_sweeps(0);
  const double setup_s = seconds_since(t0);
  const double setup_cpu_s = cpu_seconds() - c0;
  t0 = std::chrono::steady_clock::now();
  c0 = cpu_seconds();
  const std::int64_t updates = world.benchmark_sweeps(sweeps);
  const double sweep_s = std::max(0.0, seconds_since(t0) - setup_s);
  const double sweep_cpu_s = std::max(0.0, cpu_seconds() - c0 - setup_cpu_s);
  const double ns_per_update = updates > 0 ? 1e9 * sweep_s / static_cast<double>(updates) : 0.0;
  const double cpu_ns_per_update = updates > 0 ? 1e9 * sweep_cpu_s / static_cast<double>(updates) : 0.0;

  const ContactCounts cc = count_contacts(world);
  const int constraints = world.last_report().n_constraints;
  const double n = static_cast<double>(world.n_disks());
  nlohmann::ordered_json j;
  j["disks"] = world.n_disks();
  j["contacts"] = cc.contacts;
  j["constraints"] = constraints;
  j["bonded"] = cc.bonded;
  j["sweeps"] = sweeps;
  j["ns_per_contact_update"] = ns_per_update;
  j["cpu_ns_per_contact_update"] = cpu_ns_per_update;
  j["seconds"] = sweep_s;
  j["setup_seconds"] = setup_s;
  j["steps"] = o.steps;
  j["ms_per_step"] = 1e3 * step_s;
  j["cpu_ms_per_step"] = 1e3 * step_cpu_s;
  j["iterations_per_step"] = static_cast<double>(iterations) / o.steps;
  j["ns_per_contact_update_in_steps"] =
      iterations > 0 ? 1e9 * step_s * o.steps / (static_cast<double>(iterations) * constraints) : 0.0;
  j["bytes_per_disk"] = static_cast<double>(world.memory_bytes()) / n;
  // Peak RSS while stepping (whole process: program and libraries included,
  // about 5 MB); the construction's peak separately. Without the reset both
  // are the peak of the whole run.
  j["peak_rss_bytes_per_disk"] = static_cast<double>(step_peak) / n;
  j["peak_rss_build_bytes_per_disk"] = static_cast<double>(std::max(build_peak, step_peak)) / n;
  j["rss_bytes_per_disk"] = static_cast<double>(rss_bytes()) / n;
  j["peak_rss_reset"] = peak_reset;
  j["build_seconds"] = build_s;
  j["seed"] = o.seed;
  j["threads"] = o.threads;
  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    fmt::print("disks {}  contacts {}  constraints {}  bonded {}\n", world.n_disks(), cc.contacts,
               constraints, cc.bonded);
    fmt::print("kernel: {} sweeps, {:.2f} ns per contact update\n", sweeps, ns_per_update);
    fmt::print("steps: {:.3f} ms per step, {:.1f} NLGS sweeps per step\n", 1e3 * step_s,
               static_cast<double>(iterations) / o.steps);
    fmt::print("memory: {:.0f} bytes per disk (state + scratch), peak RSS {:.0f} bytes per disk while stepping, {:.0f} with the construction\n",
               static_cast<double>(world.memory_bytes()) / n, static_cast<double>(step_peak) / n,
               static_cast<double>(std::max(build_peak, step_peak)) / n);
    fmt::print("(CPU time: {:.2f} ns per contact update, {:.3f} ms per step)\n", cpu_ns_per_update,
               1e3 * step_cpu_s);
  }
  return 0;
}

}  // namespace cemcd::cli
