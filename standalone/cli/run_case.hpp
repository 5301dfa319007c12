// The run driver: builds the World from a checked case (or restores it from
// DIR/checkpoint.bin with --resume), runs its stages in order and writes the
// output folder.
//
// Output safety: everything that can reject the input (the case, the World's
// own checks, the --out path, the checkpoint to resume from) is done before
// the folder is created or touched; a rejected input throws
// cemcd::InputError and leaves the folder as it was. Files are written under
// temporary names and renamed into place at the end, so the final names only
// ever hold complete files; the streamed ones (series.csv, profile.csv) stay
// under their temporary names while the run goes on, which --resume
// continues.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <csignal>
#include <string>

#include "case_file.hpp"
#include "outputs.hpp"
#include "stages.hpp"

namespace cemcd::cli {

struct RunOptions {
  bool resume = false;                           // continue from DIR/checkpoint.bin
  std::optional<std::int64_t> stop_after_steps;  // debug/test: checkpoint and stop after this world step
  // Set (to the signal's number) by a SIGINT / SIGTERM handler: the run
  // checkpoints at the end of the step under way and stops (main.cpp).
  const volatile std::sig_atomic_t* interrupt = nullptr;
};

struct RunResult {
  RunSummary summary;
  bool stopped = false;       // stopped by --stop-after-steps or a signal (nothing finalized)
  std::int64_t stopped_at = 0;
  int signal = 0;             // the signal that stopped it (0: --stop-after-steps)
  double wall_clock_s = 0.0;  // for the log line only; never written to a result file
};

// The runner of each stage kind, by name (every kind of the key registry has one).
const std::map<std::string, StageRunner>& stage_runners();

// Runs the case; diagnostics (progress, warnings) go to `log`.
// Throws InputError (bad input, folder untouched) or std::runtime_error (I/O).
RunResult run_case(const LoadedCase& loaded, const std::filesystem::path& out_dir, std::ostream& log,
                   const RunOptions& options = {});

}  // namespace cemcd::cli
