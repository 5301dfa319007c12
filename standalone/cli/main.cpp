// The `cemcd` program: command line only (CLI11). Subcommands:
//   cemcd run CASE.toml --out DIR [--set table.key=value ...] [--resume]
//   cemcd bench --disks N [--sweeps K] [--steps S] [--seed X] [--threads T] [--json]
//   cemcd bench --state DIR [--method M] [--set solver.KEY=VALUE ...] [--make-reference] [--json]
// Exit status: 0 done; 2 bad input (one line on stderr, nothing written);
// 1 failure while running (I/O); 128 + signal after SIGINT / SIGTERM
// (a checkpoint of the last finished step written first).
#include <signal.h>

#include <csignal>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench.hpp"
#include "bench_state.hpp"
#include "case_file.hpp"
#include "cemcd/types.hpp"
#include "keys.hpp"
#include "run_case.hpp"

namespace {

// SIGINT / SIGTERM during a run: the number of the signal. The run writes a
// checkpoint at the end of the step under way and exits 128 + signal; the
// handler is reset by the first signal (SA_RESETHAND), so a second one stops
// the program at once.
volatile std::sig_atomic_t g_interrupt = 0;
extern "C" void on_interrupt(int sig) { g_interrupt = sig; }

void catch_interrupts() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// Bad input is reported on exactly one line.
void print_error(const std::string& what) {
  std::string line = what;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::cerr << "cemcd: error: " << line << '\n';
}

// The exit status of a subcommand: its own, 2 for bad input, 1 for a failure
// while running; the error on one line.
template <class Command>
int exit_status_of(Command&& command) {
  try {
    return command();
  } catch (const cemcd::InputError& e) {
    print_error(e.what());
    return 2;
  } catch (const std::exception& e) {
    print_error(e.what());
    return 1;
  }
}

int run_command(const std::string& case_path, const std::string& out_dir, const std::vector<std::string>& sets,
                const cemcd::cli::RunOptions& options) {
  using namespace cemcd::cli;
  return exit_status_of([&] {
    const LoadedCase loaded = load_case(case_path, sets);
    const RunResult result = run_case(loaded, out_dir, std::cerr, options);
    if (result.stopped && result.signal) {
      std::cerr << "cemcd: interrupted (" << (result.signal == SIGINT ? "SIGINT" : "SIGTERM") << ") after step "
                << result.stopped_at << "; checkpoint in " << out_dir << ", continue with --resume\n";
      return 128 + result.signal;
    }
    if (result.stopped) {
      std::cerr << "cemcd: stopped after step " << result.stopped_at
                << " (--stop-after-steps); checkpoint in " << out_dir << ", continue with --resume\n";
      return 0;
    }
    const RunSummary& s = result.summary;
    if (s.unconverged_steps > 0)
      std::cerr << "cemcd: warning: " << s.unconverged_steps << " of " << s.steps
                << " steps reached solver.max_iter without converging (see summary.json)\n";
    if (result.wall_clock_s >= 2.0)
      std::cerr << "cemcd: done: " << s.steps << " steps in " << result.wall_clock_s
                << " s (wall clock); results in " << out_dir << '\n';
    return 0;
  });
}

}  // namespace

int main(int argc, char** argv) {
  const std::string keys = cemcd::cli::KeyRegistry::get().help_text();
  CLI::App app{"cemcd: non-smooth contact dynamics of cemented 2D granular materials", "cemcd"};
  app.set_version_flag("--version", std::string("cemcd ") + CEMCD_VERSION);
  app.require_subcommand(1);
  app.footer("\n" + keys + "\nSee 'cemcd run --help' and 'cemcd bench --help'.");

  // --- cemcd run ---
  std::string case_path, out_dir;
  std::vector<std::string> sets;
  cemcd::cli::RunOptions run_options;
  std::int64_t stop_after_steps = -1;
  CLI::App* run = app.add_subcommand("run", "run a case file and write its results into a folder");
  run->add_option("CASE", case_path, "case file (TOML)")->required();
  run->add_option("--out", out_dir, "output folder (created if missing)")->required();
  run->add_option("--set", sets, "override a key: table.key=value or disk.INDEX.key=value (repeatable)")
      ->allow_extra_args(false);
  run->add_flag("--resume", run_options.resume,
                "continue the run in DIR from DIR/checkpoint.bin (same case and --set options); the results "
                "are the same bytes as those of an uninterrupted run");
  // Debug/test only (hidden): checkpoint after this world step and stop as if killed.
  run->add_option("--stop-after-steps", stop_after_steps)->group("")->check(CLI::NonNegativeNumber);
  run->footer(
      "\nWrites DIR/bodies.csv, contacts.csv, series.csv, summary.json (and case_resolved.toml, the case as\n"
      "run; profile.csv for shear stages; vtk/ frames for ParaView; checkpoint.bin, what --resume continues\n"
      "from). series.csv and profile.csv are written as NAME.tmp while the run goes on.\n"
      "Exit status: 0 done; 2 bad input (one line on stderr, DIR untouched); 1 failure while running;\n"
      "130 / 143 interrupted by SIGINT (Ctrl-C) / SIGTERM: a checkpoint of the last step is written first\n"
      "(continue with --resume; a second signal stops at once).\n\n" +
      keys);

  // --- cemcd bench (implemented in bench.cpp) ---
  cemcd::cli::BenchOptions bench_options;
  cemcd::cli::BenchStateOptions state_options;
  CLI::App* bench = app.add_subcommand(
      "bench", "time NLGS steps on a generated sample (--disks), or measure a solver on a saved state (--state)");
  CLI::Option* disks_option = bench->add_option("--disks", bench_options.disks, "number of disks");
  CLI::Option* state_option = bench->add_option(
      "--state", state_options.state,
      "work-precision benchmark: one step from DIR/state.bin (or checkpoint.bin), measured against "
      "DIR/reference.bin after every sweep and solve");
  disks_option->excludes(state_option);
  bench->add_option("--method", state_options.method, "--state: solver.method (nlgs | nlgs_proximal | newton | admm)")
      ->needs(state_option);
  bench->add_option("--set", state_options.sets, "--state: override a solver setting, solver.KEY=VALUE (repeatable)")
      ->needs(state_option);
  bench->add_flag("--make-reference", state_options.make_reference,
                  "--state: solve the step twice with --method and --set, from its warm start and from zero "
                  "impulses; if both reach a natural-map residual <= 1e-10 and their velocities agree to 1e-8, "
                  "write DIR/reference.bin and reference.json")
      ->needs(state_option);
  bench->add_flag("--force-reference", state_options.force_reference,
                  "--make-reference: write the reference even if the checks fail (reference.json says so)");
  bench->add_flag("--reference-records", state_options.keep_records, "--make-reference: print both solves' records");
  bench->add_option("--perturb", state_options.perturb,
                    "--state: first move every free disk by this fraction of its radius, in a pseudo-random "
                    "direction (how much the step's solution depends on its data)")
      ->check(CLI::Range(0.0, 1e-2));
  bench->add_option("--state-steps", state_options.steps,
                    "--state: steps run from the state; the first is measured against the reference, every step's "
                    "work and CPU time go to \"trajectory\" (a real run's cost per step)")
      ->check(CLI::Range(1, 1000000));
  bench->add_flag("--dump-velocities", state_options.dump_velocities,
                  "--state: print every solver body's velocities beside the reference's (JSON)");
  bench->add_option("--record-ratio", state_options.record_ratio,
                    "--state: records at sweep counts growing by this ratio (and after every solve)")
      ->check(CLI::Range(1.0, 1e9));
  bench->add_option("--sweeps", bench_options.sweeps, "NLGS sweeps per step (0: solve to tolerance)");
  bench->add_option("--steps", bench_options.steps, "time steps timed");
  bench->add_option("--seed", bench_options.seed, "sample seed");
  bench->add_option("--threads", bench_options.threads, "solver.threads: NLGS threads (1 to 64)");
  bench->add_flag("--json", bench_options.json, "print the result as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    print_error(e.what());
    return 2;
  }

  if (*run) {
    if (stop_after_steps >= 0) run_options.stop_after_steps = stop_after_steps;
    run_options.interrupt = &g_interrupt;
    catch_interrupts();
    return run_command(case_path, out_dir, sets, run_options);
  }
  if (*bench) {
    if (!state_options.state.empty()) {
      state_options.json = bench_options.json;
      return exit_status_of([&] { return cemcd::cli::run_bench_state(state_options); });
    }
    if (disks_option->count() == 0) {
      print_error("bench: give --disks N (a generated sample) or --state DIR (a saved one)");
      return 2;
    }
    return exit_status_of([&] { return cemcd::cli::run_bench(bench_options); });
  }
  return 2;
}
