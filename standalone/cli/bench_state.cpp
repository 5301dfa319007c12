// `cemcd bench --state DIR`: the work-precision benchmark of the solvers
// (docs/solver.md). One step from a saved state (DIR/state.bin, or a run's
// DIR/checkpoint.bin), solved by one method; after each unit of its work (a
// sweep, a linear solve) the iterate is measured against the step's
// reference solution (DIR/reference.bin): velocity error, stress error,
// natural-map residual and the solver's own estimate, with the CPU time and
// the work so far (the measuring itself is not timed).
// --make-reference solves the step twice, by two methods, to a natural-map
// residual <= 1e-10, checks that they agree and writes DIR/reference.bin.
#include "bench_state.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "case_def.hpp"
#include "cemcd/accuracy.hpp"
#include "cemcd/byte_codec.hpp"
#include "cemcd/measure.hpp"
#include "cemcd/solver_settings.hpp"
#include "cemcd/world.hpp"
#include "checkpoint.hpp"
#include "keys.hpp"

namespace cemcd::cli {
namespace fs = std::filesystem;

namespace {

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr char kRefMagic[8] = {'C', 'E', 'M', 'C', 'D', 'R', 'E', 'F'};
constexpr std::uint32_t kRefVersion = 1;

// The step's solution: the velocities of the solver bodies and the stress.
struct Reference {
  std::vector<SolverBody> bodies;
  double sxx = 0.0, syy = 0.0, sxy = 0.0;  // Pa
};

std::string encode_reference(const Reference& r) {
  ByteWriter w;
  w.put_bytes(kRefMagic, sizeof kRefMagic);
  w.put(kRefVersion);
  w.put<std::uint64_t>(r.bodies.size());
  for (const SolverBody& b : r.bodies) {
    w.put(b.vx); w.put(b.vy); w.put(b.w); w.put(b.imx); w.put(b.imy); w.put(b.iI); w.put(b.r);
  }
  w.put(r.sxx); w.put(r.syy); w.put(r.sxy);
  return w.bytes();
}

Reference decode_reference(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 12 || bytes.compare(0, 8, std::string(kRefMagic, 8)) != 0)
    throw InputError("--state", name + " is not a cemcd reference solution");
  ByteReader r(bytes, 8, bytes.size());
  if (r.get<std::uint32_t>() != kRefVersion) throw InputError("--state", name + ": another reference format");
  Reference ref;
  ref.bodies.resize(r.get<std::uint64_t>());
  for (SolverBody& b : ref.bodies) {
    b.vx = r.get<double>(); b.vy = r.get<double>(); b.w = r.get<double>(); b.imx = r.get<double>();
    b.imy = r.get<double>(); b.iI = r.get<double>(); b.r = r.get<double>();
  }
  ref.sxx = r.get<double>(); ref.syy = r.get<double>(); ref.sxy = r.get<double>();
  return ref;
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw InputError("--state", "cannot read " + p.string());
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

WorldState load_state(const fs::path& dir) {
  fs::path p = dir / "state.bin";
  if (!fs::exists(p)) p = dir / "checkpoint.bin";
  if (!fs::exists(p)) throw InputError("--state", dir.string() + " holds neither state.bin nor checkpoint.bin");
  try {
    return read_checkpoint(p).world;
  } catch (const CheckpointError& e) {
    throw InputError("--state", e.what());
  }
}

// solver.KEY=VALUE overrides through the case file's key registry (same
// names, same types; the ranges are checked by World::set_settings).
Settings with_overrides(const Settings& settings, const std::vector<std::string>& sets) {
  CaseDef c;
  set_settings(c.world, settings);
  const KeyRegistry& reg = KeyRegistry::get();
  for (const std::string& text : sets) {
    const auto eq = text.find('=');
    const std::string path = text.substr(0, eq);
    if (eq == std::string::npos || path.rfind("solver.", 0) != 0)
      throw InputError("--set", "got '" + text + "', expected solver.KEY=VALUE");
    const std::string key = path.substr(7);
    const KeySpec* spec = reg.find_key("solver", key);
    if (spec == nullptr) throw InputError(path, "unknown key (see cemcd run --help, [solver])");
    toml::table t;
    try {
      t = toml::parse("v = " + text.substr(eq + 1));
    } catch (const toml::parse_error&) {
      t = toml::table{{"v", text.substr(eq + 1)}};  // a bare word: a string
    }
    const toml::node& v = *t.get("v");
    KeyValue value;
    switch (spec->type) {
      case ValueType::Number:
        if (!v.is_number()) throw InputError(path, "expected a number");
        value = v.value<double>().value();
        break;
      case ValueType::Integer:
        if (!v.is_integer()) throw InputError(path, "expected an integer");
        value = v.value<std::int64_t>().value();
        break;
      case ValueType::Boolean:
        if (!v.is_boolean()) throw InputError(path, "expected true or false");
        value = v.value<bool>().value();
        break;
      case ValueType::String: {
        const std::string s = v.value<std::string>().value_or("");
        if (!spec->choices.empty() && std::find(spec->choices.begin(), spec->choices.end(), s) == spec->choices.end())
          throw InputError(path, "got '" + s + "', expected one of: " + join(spec->choices, ", "));
        value = s;
        break;
      }
      default:
        throw InputError(path, "not a solver setting this benchmark can set");
    }
    spec->set(c, 0, value);
  }
  return settings_of(c.world);
}

struct Stress3 {
  double xx = 0.0, yy = 0.0, xy = 0.0;
};
Stress3 stress_of(const World& w) {
  const std::optional<double> v = sample_volume(w);
  const Stress2 s = stress_tensor(w, v ? *v : 1.0);
  return {s.xx, s.yy, 0.5 * (s.xy + s.yx)};
}
double stress_error(const Stress3& s, const Reference& r) {
  const double dx = s.xx - r.sxx, dy = s.yy - r.syy, dxy = s.xy - r.sxy;
  const double n = std::sqrt(r.sxx * r.sxx + r.syy * r.syy + 2.0 * r.sxy * r.sxy);
  const double d = std::sqrt(dx * dx + dy * dy + 2.0 * dxy * dxy);
  return n > 0.0 ? d / n : d;
}

nlohmann::ordered_json settings_json(const Settings& s) {
  nlohmann::ordered_json j;
  for (const SolverSettingSpec& spec : solver_setting_specs()) {
    switch (spec.type) {
      case SolverSettingSpec::Type::Number: j[spec.key] = setting_number(s, spec); break;
      case SolverSettingSpec::Type::Integer: j[spec.key] = s.solver.*spec.integer; break;
      case SolverSettingSpec::Type::Method: j[spec.key] = method_name(s.solver.method); break;
    }
  }
  return j;
}

nlohmann::ordered_json report_json(const StepReport& r) {
  nlohmann::ordered_json j;
  j["sweeps"] = r.iterations;
  j["solves"] = r.solves;
  j["factorizations"] = r.factorizations;
  j["converged"] = r.converged;
  j["estimate"] = std::isfinite(r.velocity_estimate) ? nlohmann::ordered_json(r.velocity_estimate)
                                                     : nlohmann::ordered_json();
  j["constraints"] = r.n_constraints;
  j["open"] = r.n_open;
  j["stick"] = r.n_stick;
  j["slide"] = r.n_slide;
  j["roll"] = r.n_roll;
  return j;
}

// One measured step. `ref` may be null (no error columns).
struct Measured {
  nlohmann::ordered_json records = nlohmann::ordered_json::array();
  nlohmann::ordered_json trajectory = nlohmann::ordered_json::array();  // per step: work, CPU time
  StepReport report;
  double cpu_s = 0.0, wall_s = 0.0;  // the step, measuring excluded
  std::vector<SolverBody> bodies;    // the solution's velocities
  std::vector<SolverBody> final_bodies;  // the velocities after the last of --state-steps
  Stress3 stress;
  NaturalMapResidual residual;
};

Measured measure_step(const WorldState& state, const Settings& settings, const Reference* ref,
                      double record_ratio, int extra_steps = 0) {
  World w{WorldState(state)};
  w.set_settings(settings);
  Measured out;
  double excluded_cpu = 0.0, excluded_wall = 0.0;
  const double cpu0 = cpu_now(), wall0 = wall_now();
  double next_record = 1.0;
  auto record = [&](const SolveProgress& p, bool last) {
    const double c = cpu_now(), t = wall_now();
    nlohmann::ordered_json r;
    r["cpu_s"] = c - cpu0 - excluded_cpu;
    r["wall_s"] = t - wall0 - excluded_wall;
    r["sweeps"] = p.sweeps;
    r["solves"] = p.solves;
    r["factorizations"] = p.factorizations;
    r["local_solves"] = p.local_solves;
    if (ref != nullptr) {
      r["velocity_error"] = relative_velocity_error(w.state().disks.solver, ref->bodies);
      r["stress_error"] = stress_error(stress_of(w), *ref);
    }
    double p_sum = 0.0;
    for (const Contact& ct : w.state().contacts) p_sum += std::abs(ct.impulse[0]);
    r["mean_normal_impulse"] = p_sum / std::max<std::size_t>(1, w.state().contacts.size());
    const NaturalMapResidual nm = w.natural_map_residual();
    r["residual"] = nm.rms;
    r["residual_max"] = nm.max;
    r["estimate"] = std::isfinite(p.estimate) ? nlohmann::ordered_json(p.estimate) : nlohmann::ordered_json();
    r["final"] = last;
    out.records.push_back(r);
    excluded_cpu += cpu_now() - c;
    excluded_wall += wall_now() - t;
  };
  int solves_recorded = -1;
  bool solved = false;
  std::int64_t local_solves = 0;
  w.set_solve_observer([&](const SolveProgress& p_in) {
    SolveProgress p = p_in;
    if (!p.solved) local_solves = p.local_solves;
    p.local_solves = local_solves;
    if (p.solved) {
      // The solve's answer, before the step moves the disks and breaks bonds
      // (a broken bond's law is not the one its impulse was solved for).
      if (!solved) {
        record(p, true);
        out.residual = w.natural_map_residual();
        out.bodies = w.state().disks.solver;
        out.stress = stress_of(w);
      }
      solved = true;
      return;
    }
    // Every linear solve; sweeps at geometrically spaced counts.
    if (p.solves != solves_recorded || static_cast<double>(p.sweeps) >= next_record) {
      record(p, false);
      solves_recorded = p.solves;
      next_record = std::max(p.sweeps + 1.0, p.sweeps * record_ratio);
    }
  });
  out.report = w.step();
  out.cpu_s = cpu_now() - cpu0 - excluded_cpu;
  out.wall_s = wall_now() - wall0 - excluded_wall;
  w.set_solve_observer({});
  out.records.back()["cpu_s"] = out.cpu_s;
  out.records.back()["wall_s"] = out.wall_s;
  // --state-steps: the trajectory goes on from the measured step; each step's work and CPU time.
  auto step_row = [](const StepReport& r, double cpu) {
    nlohmann::ordered_json row = report_json(r);
    row["residual"] = r.residual_qm;
    row["cpu_s"] = cpu;
    return row;
  };
  out.trajectory.push_back(step_row(out.report, out.cpu_s));
  for (int k = 0; k < extra_steps; ++k) {
    const double c = cpu_now();
    const StepReport r = w.step();
    out.trajectory.push_back(step_row(r, cpu_now() - c));
  }
  out.final_bodies = w.state().disks.solver;
  return out;
}


int make_reference(const fs::path& dir, const WorldState& state, const Settings& a,
                   const BenchStateOptions& o) {
  // A: the given method and settings from the step's warm start; B: the same
  // from zero impulses, another path to the solution (it is unique for the
  // proximal problem; the rigid one is not, docs/solver.md).
  Settings b = a;
  b.solver.warm_start = 0.0;
  const Measured ra = measure_step(state, a, nullptr, o.record_ratio);
  const Measured rb = measure_step(state, b, nullptr, o.record_ratio);
  const double agree = relative_velocity_error(rb.bodies, ra.bodies);
  Reference ref;
  ref.bodies = ra.bodies;
  ref.sxx = ra.stress.xx;
  ref.syy = ra.stress.yy;
  ref.sxy = ra.stress.xy;
  nlohmann::ordered_json j;
  j["state"] = dir.string();
  j["disks"] = state.disks.size();
  j["a"] = {{"settings", settings_json(a)}, {"report", report_json(ra.report)}, {"residual", ra.residual.rms},
            {"residual_max", ra.residual.max}, {"cpu_s", ra.cpu_s}};
  j["b"] = {{"settings", settings_json(b)}, {"report", report_json(rb.report)}, {"residual", rb.residual.rms},
            {"residual_max", rb.residual.max}, {"cpu_s", rb.cpu_s}};
  j["velocity_agreement"] = agree;
  if (o.keep_records) {
    j["a"]["records"] = ra.records;
    j["b"]["records"] = rb.records;
  }
  Stress3 sb = rb.stress;
  j["stress_agreement"] = stress_error(sb, ref);
  const bool ok = ra.residual.rms <= 1e-10 && rb.residual.rms <= 1e-10 && agree <= 1e-8;
  j["ok"] = ok;
  std::printf("%s\n", j.dump(o.json ? -1 : 2).c_str());
  if (!ok && !o.force_reference) {
    std::fprintf(stderr,
                 "cemcd: error: --make-reference: residuals %.3g / %.3g (need <= 1e-10), velocity agreement %.3g "
                 "(need <= 1e-8); reference not written\n",
                 ra.residual.rms, rb.residual.rms, agree);
    return 1;
  }
  const std::string bytes = encode_reference(ref);
  const fs::path tmp = dir / "reference.bin.tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, dir / "reference.bin");
  std::ofstream(dir / "reference.json") << j.dump(2) << '\n';
  return 0;
}

}  // namespace

// Moves every free disk by a pseudo-random vector of length perturb x its
// radius (the same for the same state): how much do the step's velocities
// depend on data known only to that precision?
void perturb_positions(WorldState& s, double perturb) {
  if (!(perturb > 0.0)) return;
  std::uint64_t z = 0x9E3779B97F4A7C15ull;
  auto next = [&z]() {
    z += 0x9E3779B97F4A7C15ull;
    std::uint64_t x = z;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((x ^ (x >> 31)) >> 11) * 0x1.0p-53;
  };
  for (std::size_t k = 0; k < s.disks.size(); ++k) {
    const double a = 2.0 * M_PI * next();
    if (s.disks.flags[k] != 0) continue;
    s.disks.x[k] += perturb * s.disks.r[k] * std::cos(a);
    s.disks.y[k] += perturb * s.disks.r[k] * std::sin(a);
  }
}

int run_bench_state(const BenchStateOptions& o) {
  const fs::path dir = o.state;
  WorldState state = load_state(dir);
  perturb_positions(state, o.perturb);
  Settings settings = settings_of(state);
  if (!o.method.empty()) {
    bool found = false;
    for (SolverMethod m : {SolverMethod::Nlgs, SolverMethod::Newton, SolverMethod::ProximalNlgs, SolverMethod::Admm})
      if (o.method == method_name(m)) {
        settings.solver.method = m;
        found = true;
      }
    if (!found) throw InputError("--method", "got '" + o.method + "', expected nlgs, nlgs_proximal, newton or admm");
  }
  settings = with_overrides(settings, o.sets);
  if (o.make_reference) return make_reference(dir, state, settings, o);
  std::optional<Reference> ref;
  if (fs::exists(dir / "reference.bin")) ref = decode_reference(read_file(dir / "reference.bin"), "reference.bin");
  if (ref && ref->bodies.size() != state.disks.solver.size())
    throw InputError("--state", "reference.bin has another number of bodies than the state");
  const Measured m = measure_step(state, settings, ref ? &*ref : nullptr, o.record_ratio, o.steps - 1);
  nlohmann::ordered_json j;
  j["state"] = dir.string();
  j["disks"] = state.disks.size();
  j["contacts"] = m.report.n_constraints;
  j["settings"] = settings_json(settings);
  j["report"] = report_json(m.report);
  j["cpu_s"] = m.cpu_s;
  j["wall_s"] = m.wall_s;
  if (ref) {
    j["velocity_error"] = relative_velocity_error(m.bodies, ref->bodies);
    j["stress_error"] = stress_error(m.stress, *ref);
  }
  j["residual"] = m.residual.rms;
  j["records"] = m.records;
  if (o.steps > 1) {
    j["trajectory"] = m.trajectory;
    double cpu = 0.0;
    int unconverged = 0;
    for (const auto& r : m.trajectory) {
      cpu += r["cpu_s"].get<double>();
      unconverged += r["converged"].get<bool>() ? 0 : 1;
    }
    j["trajectory_cpu_s"] = cpu;
    j["trajectory_unconverged"] = unconverged;
  }
  if (o.dump_velocities) {
    nlohmann::ordered_json v = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < m.final_bodies.size(); ++k) {
      const SolverBody& b = m.final_bodies[k];
      nlohmann::ordered_json row = {b.vx, b.vy, b.w, b.imx, b.imy, b.iI, b.r};
      if (ref) row.insert(row.end(), {ref->bodies[k].vx, ref->bodies[k].vy, ref->bodies[k].w});
      v.push_back(row);
    }
    j["bodies"] = v;
  }
  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    fmt::print("{}: {} disks, {} contacts in the solve, method {}\n", dir.string(), state.disks.size(),
               m.report.n_constraints, method_name(settings.solver.method));
    fmt::print("  {} sweeps, {} solves, {} factorizations, {:.4f} s CPU ({:.4f} s wall)\n", m.report.iterations,
               m.report.solves, m.report.factorizations, m.cpu_s, m.wall_s);
    if (ref)
      fmt::print("  velocity error {:.3e}, stress error {:.3e}, natural-map residual {:.3e}, estimate {:.3e}\n",
                 relative_velocity_error(m.bodies, ref->bodies), stress_error(m.stress, *ref), m.residual.rms,
                 m.report.velocity_estimate);
  }
  return 0;
}

}  // namespace cemcd::cli
