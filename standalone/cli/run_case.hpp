// The run driver: builds the World from a checked case, runs its stages in
// order and writes the output folder.
//
// Output safety: everything that can reject the input (the case, the World's
// own checks, the --out path) is done before the folder is created or
// touched; a rejected input throws cemcd::InputError and leaves the folder as
// it was. Files are written under temporary names and renamed into place at
// the end, so the final names only ever hold complete files.
#pragma once

#include <filesystem>
#include <map>
#include <ostream>
#include <string>

#include "case_file.hpp"
#include "outputs.hpp"
#include "stages.hpp"

namespace cemcd::cli {

struct RunResult {
  RunSummary summary;
  double wall_clock_s = 0.0;  // for the log line only; never written to a result file
};

// The runner of each stage kind, by name (every kind of the key registry has one).
const std::map<std::string, StageRunner>& stage_runners();

// Runs the case; diagnostics (progress, warnings) go to `log`.
// Throws InputError (bad input, folder untouched) or std::runtime_error (I/O).
RunResult run_case(const LoadedCase& loaded, const std::filesystem::path& out_dir, std::ostream& log);

}  // namespace cemcd::cli
