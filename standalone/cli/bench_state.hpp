// `cemcd bench --state DIR`: the solvers' work-precision benchmark on a saved
// state (bench_state.cpp). main.cpp parses the options and calls run_bench_state.
#pragma once

#include <string>
#include <vector>

namespace cemcd::cli {

struct BenchStateOptions {
  std::string state;                   // folder with state.bin (or checkpoint.bin) and reference.bin
  std::string method;                  // solver.method; empty: the state's own
  std::vector<std::string> sets;       // solver.KEY=VALUE overrides
  bool make_reference = false;         // solve twice (warm start, zero start) with method and sets, write reference.bin
  double record_ratio = 1.05;          // records at sweep counts growing by this ratio (and every solve)
  bool force_reference = false;       // --make-reference: write it even if the checks fail (diagnostics)
  bool keep_records = false;          // --make-reference: print both solves' records
  bool dump_velocities = false;       // print every solver body's velocities (and the reference's)
  double perturb = 0.0;                // move each free disk by this x its radius first (sensitivity)
  int steps = 1;                       // steps run; only the first is measured (trajectory checks)
  bool json = false;
};

// Returns the process exit status; throws InputError on bad options or files.
int run_bench_state(const BenchStateOptions& options);

}  // namespace cemcd::cli
