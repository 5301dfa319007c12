// `cemcd bench`: a timing run on a generated sample (written by the lead in
// bench.cpp). main.cpp only parses the options and calls run_bench.
#pragma once

namespace cemcd::cli {

struct BenchOptions {
  long disks = 10000;   // number of disks of the generated sample
  int sweeps = 0;       // NLGS sweeps per step (0: solve to tolerance)
  int steps = 20;       // time steps timed
  bool json = false;    // print the result as JSON on stdout
  unsigned seed = 1;    // sample seed
  int threads = 1;      // solver.threads (NLGS threads)
};

// Returns the process exit status.
int run_bench(const BenchOptions& options);

}  // namespace cemcd::cli
