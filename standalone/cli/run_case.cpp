#include "run_case.hpp"

#include <stdexcept>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "cemcd/measure.hpp"
#include "cemcd/world.hpp"
#include "observe.hpp"
#include "stage_context.hpp"

namespace cemcd::cli {
namespace fs = std::filesystem;

const std::map<std::string, StageRunner>& stage_runners() {
  static const std::map<std::string, StageRunner> kinds = {
      {"steps", {run_steps_stage, steps_stage_length}},
  };
  return kinds;
}

namespace {

void check_out_dir(const fs::path& out_dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(out_dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError("--out", fmt::format("'{}' exists and is not a directory", out_dir.string()));
}

std::vector<const StageRunner*> kinds_of(const CaseDef& def) {
  std::vector<const StageRunner*> out;
  for (const StageDef& s : def.stages) {
    const auto it = stage_runners().find(s.kind);
    if (it == stage_runners().end())  // the registry accepted a kind no runner implements
      throw std::logic_error(fmt::format("stage kind \"{}\" has no runner", s.kind));
    out.push_back(&it->second);
  }
  return out;
}

// Removes the output folder if this run created it and it stayed empty.
struct CreatedDir {
  fs::path path;
  bool created = false;
  bool keep = false;
  ~CreatedDir() {
    if (created && !keep) {
      std::error_code ec;
      fs::remove(path, ec);  // only if empty
    }
  }
};

}  // namespace

RunResult run_case(const LoadedCase& loaded, const fs::path& out_dir, std::ostream& log) {
  const CaseDef& def = loaded.def;
  // --- everything that can reject the input, before the folder is touched ---
  check_out_dir(out_dir);
  const std::vector<const StageRunner*> kinds = kinds_of(def);
  World world(def.world);  // throws InputError (overlaps, disks outside walls, ...)
  std::optional<std::int64_t> planned_steps = 0;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const auto n = kinds[i]->planned_steps(def.stages[i]);
    planned_steps = (planned_steps && n) ? std::optional<std::int64_t>(*planned_steps + *n) : std::nullopt;
  }

  RunResult result;
  RunSummary& summary = result.summary;
  summary.disks = world.n_disks();
  summary.dt_s = def.world.solver.dt;
  summary.stress_scale_pa = def.stress_scale_pa;
  summary.bonds_at_start = count_contacts(world).bonded;

  // --- the output folder ---
  CreatedDir dir{out_dir};
  dir.created = !fs::exists(out_dir);
  fs::create_directories(out_dir);
  SeriesWriter series(out_dir);
  Progress progress(log, planned_steps);
  StageContext ctx(world, def, series, progress, log);

  for (std::size_t i = 0; i < def.stages.size(); ++i) {
    const StageDef& stage = def.stages[i];
    ctx.begin_stage(i, stage, kinds[i]->planned_steps(stage));
    kinds[i]->run(ctx, stage);
    summary.stages.push_back({stage.kind, ctx.stage_steps_done(), world.step_index(), world.time()});
  }

  const StepTally& tally = ctx.tally();
  summary.steps = world.step_index();
  summary.time_s = world.time();
  summary.final_state = observe(world, ctx.y_wall0_m(), def.stress_scale_pa);
  summary.unconverged_steps = tally.unconverged_steps;
  summary.max_iterations = tally.max_iterations;
  summary.mean_iterations = tally.steps ? tally.sum_iterations / static_cast<double>(tally.steps) : 0.0;
  summary.series_rows = series.rows();

  // --- complete files under temporary names, then renamed into place ---
  AtomicFile bodies(out_dir / "bodies.csv");
  write_bodies_csv(bodies.stream(), world);
  bodies.finish();
  AtomicFile contacts(out_dir / "contacts.csv");
  write_contacts_csv(contacts.stream(), world);
  contacts.finish();
  AtomicFile resolved(out_dir / "case_resolved.toml");
  resolved.stream() << loaded.resolved_toml;
  resolved.finish();
  AtomicFile summary_file(out_dir / "summary.json");
  write_summary_json(summary_file.stream(), summary);
  summary_file.finish();
  series.file().finish();

  series.file().commit();
  bodies.commit();
  contacts.commit();
  resolved.commit();
  summary_file.commit();  // last: its presence means the run is complete
  dir.keep = true;
  result.wall_clock_s = progress.elapsed_s();
  return result;
}

}  // namespace cemcd::cli
