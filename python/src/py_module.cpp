// The extension cemcd._core: the classes Case and Simulation, run_case (the
// whole `cemcd run`), the key registry, and the exceptions. The package
// cemcd (python/cemcd/) re-exports them; docs/python.md shows their use.
#include <csignal>
#include <cstdint>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "cemcd/measure.hpp"
#include "cemcd/types.hpp"
#include "keys.hpp"
#include "py_arrays.hpp"
#include "py_case.hpp"
#include "py_sim.hpp"
#include "py_values.hpp"
#include "run_case.hpp"

namespace pb = pybind11;
using namespace pybind11::literals;
using cemcd::py::CaseBuilder;
using cemcd::py::Simulation;

namespace {

// The message as `cemcd run` prints it after "cemcd: error: ": one line.
std::string one_line(std::string what) {
  for (char& c : what)
    if (c == '\n' || c == '\r') c = ' ';
  return what;
}

// "stage[1].gamma_max" -> "stage.1.gamma_max": the override's spelling.
std::string override_path(std::string key) {
  std::string out;
  for (char c : key) {
    if (c == '[') out += '.';
    else if (c != ']') out += c;
  }
  return out;
}

// "stage.1.gamma_max" -> "stage[1].gamma_max": toml++'s path spelling (at_path).
std::string table_path(const std::string& key) {
  std::string out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const bool index = !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
    out += index ? "[" + part + "]" : (out.empty() ? "" : ".") + part;
    if (dot == std::string::npos) return out;
    start = dot + 1;
  }
}

std::vector<double> column(const pb::object& values, const char* name) {
  if (values.is_none()) return {};
  try {
    return values.cast<std::vector<double>>();
  } catch (const pb::cast_error&) {
    const pb::array_t<double, pb::array::c_style | pb::array::forcecast> a(values);
    if (a.ndim() != 1) throw cemcd::InputError(std::string("disk.") + name, "expected a 1-D array, one value per disk");
    return std::vector<double>(a.data(), a.data() + a.size());
  }
}

pb::dict case_info(const cemcd::cli::LoadedCase& loaded) {
  pb::dict d;
  const auto& def = loaded.def;
  d["n_disks"] = def.start ? def.start->world->disks.size() : def.world.disks.size();
  pb::list kinds;
  for (const auto& s : def.stages) kinds.append(s.kind);
  d["stages"] = kinds;
  d["stress_scale"] = def.stress_scale_pa;
  d["d_mean"] = def.laws.d_mean;
  d["case_hash"] = loaded.case_hash;
  d["resolved_toml"] = loaded.resolved_toml;
  return d;
}

// SIGINT / SIGTERM while run_case runs without the GIL: the run checkpoints
// at the end of its step and stops, as `cemcd run` does; Python's handlers
// are put back afterwards. Only from the main thread (signals go there).
volatile std::sig_atomic_t g_interrupt = 0;
extern "C" void on_interrupt(int sig) { g_interrupt = sig; }

struct InterruptGuard {
  bool active = false;
  struct sigaction old_int {}, old_term {};
  explicit InterruptGuard(bool main_thread) : active(main_thread) {
    g_interrupt = 0;
    if (!active) return;
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~InterruptGuard() {
    if (!active) return;
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

bool in_main_thread() {
  const pb::module_ threading = pb::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

// Steps of a Simulation with a Python callback: after every `every`-th step
// and after the last step of a stage, callback(sim); False from it stops.
// `until`: when to stop (after a step; true when it ended a stage).
template <class Until>
std::int64_t drive(Simulation& sim, const pb::object& self, const pb::object& callback, std::int64_t every,
                   Until until) {
  if (every < 1) throw cemcd::InputError("every", pb::str("expected an integer >= 1 (steps), got {}").format(every));
  std::int64_t n = 0;
  for (;;) {
    const std::int64_t before = sim.steps_taken();
    const bool stage_ended = sim.step();
    n += sim.steps_taken() - before;
    if (PyErr_CheckSignals() != 0) throw pb::error_already_set();  // Ctrl-C: between two steps
    if (!callback.is_none() && (stage_ended || (sim.steps_taken() > before && n % every == 0))) {
      const pb::object r = callback(self);
      if (!r.is_none() && !r.cast<bool>()) break;
    }
    if (until(stage_ended, n)) break;
  }
  return n;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "cemcd's core and case-file layer (see the package cemcd and docs/python.md)";
  m.attr("__version__") = CEMCD_VERSION;

  static pb::exception<cemcd::InputError> input_error(m, "InputError", PyExc_ValueError);
  pb::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cemcd::InputError& e) {
      const pb::object type = pb::reinterpret_borrow<pb::object>(input_error.ptr());
      pb::object err = type(one_line(e.what()));
      err.attr("key") = e.key();
      PyErr_SetObject(input_error.ptr(), err.ptr());
    }
  });
  input_error.doc() =
      "Bad input: the message is the line `cemcd run` prints after 'cemcd: error: '; .key names the key path "
      "(e.g. 'solver.dt', 'disk[3].r', 'stage[0].steps').";

  m.def("help_text", [] { return cemcd::cli::KeyRegistry::get().help_text(); },
        "The key table of `cemcd --help`: every table and key, its type, unit, default and meaning.");
  m.def(
      "keys",
      [] {
        pb::list out;
        for (const auto& k : cemcd::cli::KeyRegistry::get().keys()) {
          pb::dict d;
          d["table"] = k.table;
          d["key"] = k.key;
          d["type"] = cemcd::cli::type_name(k.type);
          d["unit"] = k.unit;
          d["default"] = k.default_text;
          d["required"] = k.required;
          d["range"] = k.range.text();
          d["choices"] = k.choices;
          d["stage_kinds"] = k.stage_kinds;
          d["meaning"] = k.meaning;
          out.append(d);
        }
        return out;
      },
      "The case-file key registry (one dict per key: table, key, type, unit, default, required, range, "
      "choices, stage_kinds, meaning): the keys Case.set takes.");

  pb::class_<CaseBuilder>(m, "Case", R"(A case: what a case file holds, built or edited from Python.

Every change is checked at once against the case file's key registry (the
same names, types, units, ranges and messages: cemcd.keys()); a refused
change raises InputError and leaves the case as it was. Keys are set as
`cemcd run --set` sets them ("solver.dt", "stage.1.gamma_max" or
"stage[1].gamma_max"), in the units of the registry (SI: m, s, Pa, kg/m^3).
The case as a whole (disks or a sample, at least one stage) is checked by
check() and when a Simulation is made from it.)")
      .def(pb::init<std::string>(), "source_name"_a = "<python>",
           "An empty case; source_name names it in messages, and a relative [sample] from is taken from its "
           "folder.")
      .def_static("from_file", &CaseBuilder::from_file, "path"_a, "set"_a = std::vector<std::string>{},
                  "A case file (TOML), with overrides ('table.key=value', as `cemcd run --set`).")
      .def_static("from_text", &CaseBuilder::from_text, "text"_a, "source_name"_a = "<text>",
                  "set"_a = std::vector<std::string>{}, "A case from TOML text.")
      .def(
          "set",
          [](CaseBuilder& c, const std::string& key, const pb::handle& value) {
            const std::string path = override_path(key);
            c.set(path + "=" + cemcd::py::toml_text(path, value));
          },
          "key"_a, "value"_a,
          "Sets a key ('table.key' or 'table.INDEX.key'), as `--set table.key=VALUE`: numbers in the key's "
          "unit (cemcd.keys()), [x, y] as a pair.")
      .def("__setitem__",
           [](CaseBuilder& c, const std::string& key, const pb::handle& value) {
             const std::string path = override_path(key);
             c.set(path + "=" + cemcd::py::toml_text(path, value));
           })
      .def("set_override", &CaseBuilder::set, "text"_a, "An override exactly as `cemcd run --set TEXT`.")
      .def(
          "get",
          [](const CaseBuilder& c, const std::string& key) -> pb::object {
            const toml::node_view<const toml::node> node = c.table().at_path(table_path(override_path(key)));
            return node ? cemcd::py::to_python(*node.node()) : pb::none();
          },
          "key"_a, "The value given for a key (None if the case does not give it: then its default applies).")
      .def("__getitem__",
           [](const CaseBuilder& c, const std::string& key) -> pb::object {
             const toml::node_view<const toml::node> node = c.table().at_path(table_path(override_path(key)));
             if (!node) throw pb::key_error(key);
             return cemcd::py::to_python(*node.node());
           })
      .def(
          "add_stage",
          [](CaseBuilder& c, const std::string& kind, const pb::kwargs& keys) {
            std::vector<std::string> texts;
            for (const auto& [k, v] : keys) {
              const std::string key = pb::str(k).cast<std::string>();
              texts.push_back(key + "=" + cemcd::py::toml_text("stage." + key, v));
            }
            return c.add_stage(kind, texts);
          },
          "kind"_a,
          "Appends a [[stage]] of this kind ('steps', 'aggregate', 'densify', 'confine', 'shear') with its keys "
          "(e.g. sigma_star=0.3, gamma_max=0.1; units of the registry); returns its index.")
      .def(
          "set_disks",
          [](CaseBuilder& c, const pb::object& x, const pb::object& y, const pb::object& r, const pb::object& theta,
             const pb::object& vx, const pb::object& vy, const pb::object& w, const pb::object& fixed) {
            cemcd::py::DiskColumns d;
            d.x = column(x, "x");
            d.y = column(y, "y");
            d.r = column(r, "r");
            d.theta = column(theta, "theta");
            d.vx = column(vx, "vx");
            d.vy = column(vy, "vy");
            d.w = column(w, "w");
            if (!fixed.is_none())
              for (const pb::handle f : fixed) d.fixed.push_back(PyObject_IsTrue(f.ptr()) == 1);
            c.set_disks(d);
          },
          "x"_a, "y"_a, "r"_a, "theta"_a = pb::none(), "vx"_a = pb::none(), "vy"_a = pb::none(),
          "w"_a = pb::none(), "fixed"_a = pb::none(),
          "Replaces the [[disk]] tables: one disk per entry of x, y (centre, m) and r (radius, m); optional "
          "theta (rad), vx, vy (m/s), w (rad/s), fixed (bool).")
      .def("remove", &CaseBuilder::remove, "key"_a,
           "Removes a key ('solver.dt', 'stage.1.gamma_max') or a table ('world', 'stage.1').")
      .def_property_readonly("text", &CaseBuilder::text, "The case as TOML (a case file `cemcd run` takes).")
      .def_property_readonly("source_name", &CaseBuilder::source_name)
      .def(
          "check", [](const CaseBuilder& c) { return case_info(c.check()); },
          "The whole check of `cemcd run` (raises InputError); returns n_disks, stages, stress_scale (Pa), "
          "d_mean (m), case_hash and resolved_toml.")
      .def("__repr__", [](const CaseBuilder& c) { return "<cemcd.Case " + c.source_name() + ">"; });

  pb::class_<Simulation>(m, "Simulation", R"(A world run through its case's stages, as `cemcd run` runs it.

The same calls in the same order as the command's stage runners: the state
after each step is the same bits as the command's. Nothing is written to
files (run_case does). SI units throughout (m, s, rad, Pa, N/m per unit
thickness).)")
      .def(pb::init([](const CaseBuilder& c) { return Simulation(c.check()); }), "case"_a,
           "Builds the world of the case (InputError if the case or its world is refused).")
      .def_static(
          "from_checkpoint",
          [](const std::filesystem::path& path, const CaseBuilder* c) {
            namespace fs = std::filesystem;
            std::error_code ec;
            const fs::path file = fs::is_directory(path, ec) ? path / "checkpoint.bin" : path;
            return Simulation::from_checkpoint(file, c ? std::optional(c->check()) : std::nullopt);
          },
          "path"_a, "case"_a = nullptr,
          "The state saved in a run's checkpoint (DIR or DIR/checkpoint.bin). With the case it was run with, "
          "its stages go on from where it was; without, the world has no stages and steps as it is.")
      .def(
          "step",
          [](pb::object self, std::int64_t n, const pb::object& callback, std::int64_t every) {
            Simulation& sim = self.cast<Simulation&>();
            if (n < 0) throw cemcd::InputError("n", "expected an integer >= 0 (steps)");
            if (n == 0) return std::int64_t{0};
            return drive(sim, self, callback, every, [&](bool, std::int64_t done) { return done >= n; });
          },
          "n"_a = 1, "callback"_a = pb::none(), "every"_a = 1,
          "Takes n time steps of the current stage (going on into the next ones; after the last, plain steps). "
          "callback(sim) after every `every`-th step and after a stage's last step; returning False stops. "
          "Returns the steps taken.")
      .def(
          "run_stage",
          [](pb::object self, const pb::object& callback, std::int64_t every) {
            Simulation& sim = self.cast<Simulation&>();
            if (sim.stages_done()) return false;
            const std::size_t index = sim.stage_index();
            drive(sim, self, callback, every, [&](bool ended, std::int64_t) { return ended; });
            return sim.stage_index() > index;
          },
          "callback"_a = pb::none(), "every"_a = 1,
          "Runs the current stage to its end (its criterion, gamma_max, max_time or steps). callback as for "
          "step(). Returns True if the stage ended (False: stopped by the callback, or no stage left).")
      .def(
          "run",
          [](pb::object self, const pb::object& callback, std::int64_t every) {
            Simulation& sim = self.cast<Simulation&>();
            if (sim.stages_done()) return true;
            drive(sim, self, callback, every, [&](bool, std::int64_t) { return sim.stages_done(); });
            return sim.stages_done();
          },
          "callback"_a = pb::none(), "every"_a = 1,
          "Runs every stage left, as `cemcd run`. Returns True once all are done (False: stopped by the "
          "callback).")
      .def_property_readonly("time", [](const Simulation& s) { return s.world().time(); }, "Simulated time, s.")
      .def_property_readonly("step_index", [](const Simulation& s) { return s.world().step_index(); },
                             "Time steps done since the world was built.")
      .def_property_readonly("n_disks", [](const Simulation& s) { return s.world().n_disks(); })
      .def_property_readonly("dt", [](const Simulation& s) { return s.world().state().step.dt; },
                             "The time step in force, s.")
      .def_property_readonly("n_stages", &Simulation::n_stages)
      .def_property_readonly("stage_index", &Simulation::stage_index, "The current stage (n_stages once all are done).")
      .def_property_readonly("stage_kind", &Simulation::stage_kind, "The current stage's kind ('' once all are done).")
      .def_property_readonly("stages_done", &Simulation::stages_done)
      .def_property_readonly("stage_steps", [](const Simulation& s) { return s.book().stage_steps_done; },
                             "Steps done in the current stage.")
      .def_property_readonly("gamma", &Simulation::stage_gamma,
                             "Shear strain x_wall / H since the start of the current (or last) protocol stage, "
                             "dimensionless (None before one began).")
      .def_property_readonly("stage_progress",
                             [](const Simulation& s) { return cemcd::py::stage_progress_dict(s.book().progress); },
                             "The protocol stage's progress: kind, steps, dt (s), sigma_wall (Pa), v_ref (m/s), "
                             "done, timed_out, height0 (m), x_shift0 (m), v_wall (m/s), attached.")
      .def_property_readonly("last_report", [](const Simulation& s) { return cemcd::py::step_report_dict(s.world().last_report()); },
                             "What the last step did: NLGS sweeps, convergence, contact status counts, bonds.")
      .def_property_readonly("unconverged_steps", [](const Simulation& s) { return s.book().tally.unconverged_steps; },
                             "Steps that reached solver.max_iter (as summary.json).")
      .def("disks", [](const Simulation& s) { return cemcd::py::disk_arrays(s.world()); },
           "The disks by id as numpy arrays: id, x, y (m; x in [0, width) if periodic), theta (rad), vx, vy (m/s), "
           "w (rad/s), r (m), flags (1 fixed, 2 on the bottom wall, 4 on the top wall).")
      .def("contacts", [](const Simulation& s) { return cemcd::py::contact_arrays(s.world()); },
           "The contacts that touch, carry a force or are bonded, as contacts.csv: i, j (ids; -1 bottom, -2 top "
           "wall), n (unit normal i->j, k x 2), point, branch (m, k x 2), fn (N/m, compression +), ft (N/m), "
           "m (rolling couple, N), gap (m, negative: overlap), l (mean diameter, m), bonded.")
      .def("state", [](const Simulation& s) { return cemcd::py::state_arrays(s.world().state()); },
           "The whole state, one copy: disks (internal order), every persistent contact with its impulses "
           "(normal, tangential N s/m, rolling N s) and bond (anchor, point_b, ref_a m), walls, counters.")
      .def("observe", [](const Simulation& s) { return cemcd::py::observation_dict(s.observe()); },
           "A series.csv row of the present state: stresses sxx, syy, sxy, syx (Pa), void_ratio, p_star, q_star, "
           "gamma, eps_p, eps_q (from the current protocol stage's start), y_wall, x_wall (m), counts, solver "
           "figures, kinetic_energy (J/m), sigma_star, v_wall (m/s), inertia_number; None where undefined.")
      .def(
          "stress",
          [](const Simulation& s, const pb::object& slab) {
            const cemcd::World& w = s.world();
            std::optional<cemcd::Slab> band;
            if (!slab.is_none()) {
              const auto ys = slab.cast<std::pair<double, double>>();
              band = cemcd::Slab{ys.first, ys.second};
            }
            const std::optional<double> volume_whole = cemcd::sample_volume(w);
            if (!volume_whole) throw cemcd::InputError("stress", "needs two walls and a periodic width");
            const double width = w.state().width;
            const double volume = band ? (band->y_hi - band->y_lo) * width : *volume_whole;
            if (!(volume > 0.0)) throw cemcd::InputError("slab", "expected (y_lo, y_hi) with y_hi > y_lo, m");
            const cemcd::Stress2 t = cemcd::stress_tensor(w, volume, band);
            const cemcd::Principal p = cemcd::principal(t);
            pb::array_t<double> sigma({2, 2});
            auto v = sigma.mutable_unchecked<2>();
            v(0, 0) = t.xx, v(0, 1) = t.xy, v(1, 0) = t.yx, v(1, 1) = t.yy;
            pb::dict d;
            d["sigma"] = sigma;
            d["s1"] = p.s1;
            d["s3"] = p.s3;
            d["angle"] = p.angle;
            const double scale = s.stress_scale_pa();
            d["p_star"] = scale > 0 ? pb::object(pb::float_(cemcd::p_star(p, scale))) : pb::none();
            d["q_star"] = scale > 0 ? pb::object(pb::float_(cemcd::q_star(p, scale))) : pb::none();
            d["void_ratio"] = cemcd::void_ratio(volume, cemcd::solid_area(w, band));
            return d;
          },
          "slab"_a = pb::none(),
          "The stress from the contact forces (paper Eqs. 12-13) over the sample, or the slab (y_lo, y_hi) in m: "
          "sigma (2 x 2, Pa, compression positive; sigma[0, 1] = sxy), s1, s3 (Pa), angle (rad), p_star, q_star "
          "(over the case's stress scale), void_ratio.")
      .def_property_readonly("kinetic_energy", [](const Simulation& s) { return s.world().kinetic_energy(); },
                             "Of the disks, J/m.");

  m.def(
      "run_case",
      [](const CaseBuilder& c, const std::filesystem::path& out, bool resume) {
        const cemcd::cli::LoadedCase loaded = c.check();
        cemcd::cli::RunOptions options;
        options.resume = resume;
        options.interrupt = &g_interrupt;
        const bool main_thread = in_main_thread();
        cemcd::cli::RunResult result;
        {
          const pb::gil_scoped_release release;
          const InterruptGuard guard(main_thread);
          result = cemcd::cli::run_case(loaded, out, std::cerr, options);
        }
        if (result.stopped && result.signal == SIGINT) {
          PyErr_SetNone(PyExc_KeyboardInterrupt);
          throw pb::error_already_set();
        }
        if (result.stopped && result.signal == SIGTERM) std::raise(SIGTERM);  // Python's own handling, now restored
        pb::dict d;
        d["stopped"] = result.stopped;
        d["stopped_at"] = result.stopped_at;
        d["signal"] = result.signal;
        d["steps"] = result.summary.steps;
        d["wall_clock_s"] = result.wall_clock_s;
        return d;
      },
      "case"_a, "out"_a, "resume"_a = false,
      "Runs the case into the folder `out` exactly as `cemcd run CASE --out OUT [--resume]` (the same files, "
      "the same bytes; progress on stderr). Ctrl-C checkpoints the step under way and raises "
      "KeyboardInterrupt (continue with resume=True). Returns stopped, stopped_at, signal, steps, wall_clock_s.");
}
