#include "run_case.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "cemcd/measure.hpp"
#include "cemcd/world.hpp"
#include "checkpoint.hpp"
#include "dir_lock.hpp"
#include "cemcd/observe.hpp"
#include "profile_output.hpp"
#include "stage_context.hpp"
#include "vtk_output.hpp"

namespace cemcd::cli {
namespace fs = std::filesystem;

const std::map<std::string, StageRunner>& stage_runners() {
  static const std::map<std::string, StageRunner> kinds = {
      {"steps", {run_steps_stage, steps_stage_length}},
      {"aggregate", {run_protocol_stage, unknown_length}},
      {"densify", {run_protocol_stage, unknown_length}},
      {"confine", {run_protocol_stage, unknown_length}},
      {"shear", {run_shear_stage, unknown_length}},
  };
  return kinds;
}

namespace {

void check_out_dir(const fs::path& out_dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(out_dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError("--out", fmt::format("'{}' exists and is not a directory", out_dir.string()));
  // The folder, or the nearest folder above it that exists (where it will be
  // created), must take new files: a read-only disk fails now, not at the
  // first checkpoint.
  fs::path probe = fs::absolute(out_dir, ec);
  while (!probe.empty() && !fs::exists(probe, ec) && probe != probe.parent_path()) probe = probe.parent_path();
  if (!probe.empty() && ::access(probe.c_str(), W_OK | X_OK) != 0)
    throw InputError("--out", fmt::format("cannot write into '{}' ({})", probe.string(), std::strerror(errno)));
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

bool has_shear_stage(const CaseDef& def) {
  for (const StageDef& s : def.stages)
    if (s.kind == "shear") return true;
  return false;
}

// The checkpoint --resume continues from, checked against the case.
Checkpoint checkpoint_to_resume(const fs::path& out_dir, const LoadedCase& loaded) {
  const CaseDef& def = loaded.def;
  const fs::path file = out_dir / "checkpoint.bin";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError("--resume", fmt::format("no checkpoint {} to resume from (run without --resume to start "
                                             "the case)",
                                             file.string()));
  Checkpoint c;
  try {
    c = read_checkpoint(file);
    check_world_state(c.world);
  } catch (const CheckpointError& e) {
    throw InputError("--resume", fmt::format("cannot resume from {}: {}", file.string(), e.what()));
  } catch (const InputError& e) {
    throw InputError("--resume", fmt::format("cannot resume from {}: its state is inconsistent ({})", file.string(),
                                             e.what()));
  }
  if (c.case_hash != loaded.case_hash && c.case_hash != loaded.case_hash_as_spelled)
    throw InputError("--resume", fmt::format("{} was written by another case (the resolved case differs: resume "
                                             "with the same case file and the same --set options)",
                                             file.string()));
  const std::size_t n_disks = def.start ? def.start->world->disks.size() : def.world.disks.size();
  if (c.book.stage_index > def.stages.size() || c.world.disks.size() != n_disks)
    throw InputError("--resume", fmt::format("{} does not match the case's stages or disks", file.string()));
  return c;
}

// The world of a `sample.from` case: the saved state, with the case's own
// contact law, bond kinetics, solver settings and gravity (the protocol
// stages set their laws and time step when they begin).
World world_from_start(const CaseDef& def) {
  World world(WorldState(*def.start->world));
  world.set_laws(def.world.bonded_law, def.world.unbonded_law);
  world.set_kinetics(def.world.kinetics);
  world.set_settings(settings_of(def.world));  // rescales the stored impulses to the case's dt
  world.set_gravity(def.world.gravity);
  return world;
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

std::string unverified_note(const fs::path& file) {
  return fmt::format("cemcd: note: {} has no CRC-64 (written before cemcd checkpoints carried one): its structure "
                     "and state were checked, its numbers could not be\n",
                     file.string());
}

// What summary.json records of the finished run.
RunSummary summarize(const World& world, const CaseDef& def, const RunBook& book) {
  RunSummary summary;
  summary.disks = world.n_disks();
  summary.dt_s = world.state().step.dt;
  summary.stress_scale_pa = def.stress_scale_pa;
  summary.bonds_at_start = book.bonds_at_start;
  const StepTally& tally = book.tally;
  summary.steps = world.step_index();
  summary.time_s = world.time();
  ObserveRef ref;
  ref.y_wall0_m = book.y_wall0_m;
  ref.stress_scale_pa = def.stress_scale_pa;
  ref.d_mean_m = def.laws.d_mean;
  summary.final_state = observe(world, ref, book.last);
  summary.unconverged_steps = tally.unconverged_steps;
  summary.max_iterations = tally.max_iterations;
  summary.mean_iterations = tally.steps ? tally.sum_iterations / static_cast<double>(tally.steps) : 0.0;
  summary.series_rows = book.series_rows;
  summary.profiles = book.profile_rows;
  summary.stage_records = book.stage_records;
  return summary;
}

// Complete files under temporary names, then renamed into place: a failure
// (a full disk) before the renames leaves no final name half-written.
void write_final_files(const fs::path& out_dir, const World& world, const std::string& resolved_toml,
                       const RunSummary& summary, RunFiles& files) {
  AtomicFile bodies(out_dir / "bodies.csv");
  write_bodies_csv(bodies.stream(), world);
  bodies.finish();
  AtomicFile contacts(out_dir / "contacts.csv");
  write_contacts_csv(contacts.stream(), world);
  contacts.finish();
  AtomicFile resolved(out_dir / "case_resolved.toml");
  resolved.stream() << resolved_toml;
  resolved.finish();
  AtomicFile summary_file(out_dir / "summary.json");
  write_summary_json(summary_file.stream(), summary);
  summary_file.finish();

  files.series.commit();
  if (files.profile) files.profile->commit();
  bodies.commit();
  contacts.commit();
  resolved.commit();
  summary_file.commit();  // last: its presence means the run is complete
}

// After a failure while running: the checkpoint the run can continue from,
// read back (and so verified), or why there is none.
std::string what_is_left(const fs::path& out_dir, const CaseDef& def) {
  if (def.output.checkpoint_every == 0)
    return "no checkpoint is written (output.checkpoint_every = 0): run the case again";
  const fs::path file = out_dir / "checkpoint.bin";
  std::error_code ec;
  if (!fs::exists(file, ec)) return fmt::format("no checkpoint was written yet: run the case again");
  try {
    const Checkpoint c = read_checkpoint(file);
    return fmt::format("{} (step {}) is intact: make room and continue with --resume", file.string(),
                       c.world.counters.step);
  } catch (const std::exception& e) {
    return fmt::format("{} cannot be read back ({})", file.string(), e.what());
  }
}

}  // namespace

RunResult run_case(const LoadedCase& loaded, const fs::path& out_dir, std::ostream& log,
                   const RunOptions& options) {
  const CaseDef& def = loaded.def;
  const std::uint64_t hash = loaded.case_hash;
  // --- everything that can reject the input, before the folder is touched ---
  check_out_dir(out_dir);
  const std::vector<const StageRunner*> kinds = kinds_of(def);
  std::optional<World> world_holder;
  RunBook book;
  if (options.resume) {
    Checkpoint c = checkpoint_to_resume(out_dir, loaded);
    if (!c.verified) log << unverified_note(out_dir / "checkpoint.bin");
    world_holder.emplace(std::move(c.world));
    book = std::move(c.book);
  } else {
    if (def.start) {
      if (!loaded.start_verified) log << unverified_note(def.start->checkpoint);
      world_holder.emplace(world_from_start(def));
      book.protocol = def.start->protocol;
      // The case's own creep correction, not the sample's (world_from_start
      // set the case's solver; the first stage saves it again).
      book.protocol.creep_saved = false;
    } else {
      world_holder.emplace(def.world);  // throws InputError (overlaps, disks outside walls, ...)
    }
    book.y_wall0_m = sample_height(*world_holder);
    book.bonds_at_start = count_contacts(*world_holder).bonded;
  }
  World& world = *world_holder;

  // --- the output folder ---
  CreatedDir dir{out_dir};
  dir.created = !fs::exists(out_dir);
  fs::create_directories(out_dir);
  const DirLock lock(out_dir);  // before anything in the folder changes; held to the end of the run
  const bool profile = has_shear_stage(def);
  std::optional<RunFiles> files_holder;
  if (options.resume) {
    try {
      files_holder.emplace(RunFiles{out_dir, StreamedFile::resume(out_dir / "series.csv", book.series_bytes),
                                    std::nullopt, hash});
      if (profile) files_holder->profile.emplace(StreamedFile::resume(out_dir / "profile.csv", book.profile_bytes));
    } catch (const std::runtime_error& e) {
      throw InputError("--resume", e.what());
    }
  } else {
    // A fresh start: what an earlier run left to resume from is stale now.
    std::error_code ec;
    for (const char* name : {"checkpoint.bin", "checkpoint.bin.tmp", "profile.csv", "profile.csv.tmp"})
      fs::remove(out_dir / name, ec);
    remove_vtk_files(out_dir);
    files_holder.emplace(RunFiles{out_dir, StreamedFile::create(out_dir / "series.csv", kSeriesHeader),
                                  std::nullopt, hash});
    if (profile) files_holder->profile.emplace(StreamedFile::create(out_dir / "profile.csv", kProfileHeader));
  }
  dir.keep = true;  // it holds the run's (temporary) files from now on
  RunFiles& files = *files_holder;

  RunControl control;
  control.interrupt = options.interrupt;
  // A resumed run does not stop again where the earlier one was stopped.
  if (options.stop_after_steps && *options.stop_after_steps > world.step_index())
    control.stop_after_steps = options.stop_after_steps;
  Progress progress(log);
  StageContext ctx(world, def, book, files, progress, log, control);

  RunResult result;
  try {
    for (std::size_t i = book.stage_index; i < def.stages.size(); ++i) {
      ctx.begin_stage(i);
      kinds[i]->run(ctx, def.stages[i]);
    }
    result.summary = summarize(world, def, book);
    write_final_files(out_dir, world, loaded.resolved_toml, result.summary, files);
  } catch (const StopRequested& stop) {
    result.stopped = true;
    result.signal = stop.signal;
    result.stopped_at = world.step_index();
    result.wall_clock_s = progress.elapsed_s();
    return result;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // A full disk, a lost file system, memory: say what is left to continue from.
    throw std::runtime_error(fmt::format("{}; {}", e.what(), what_is_left(out_dir, def)));
  }
  result.wall_clock_s = progress.elapsed_s();
  return result;
}

}  // namespace cemcd::cli
