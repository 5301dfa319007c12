// The case-file reader in process: defaults equal the core's, the one
// [contact] law serves both laws, overrides, messages naming value and range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "case_file.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/sample.hpp"
#include "cemcd/types.hpp"
#include "cemcd/world.hpp"
#include "keys.hpp"
#include "run_case.hpp"

namespace cemcd::test {
namespace {
using cli::parse_case;

const std::string kMinimal = "[[disk]]\nx = 0\ny = 0\nr = 0.005\n[[stage]]\nkind = \"steps\"\nsteps = 1\n";

void expect_same_law(const ContactLaw& a, const ContactLaw& b) {
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.sigma_a, b.sigma_a);
  EXPECT_EQ(a.mu_s, b.mu_s);
  EXPECT_EQ(a.mu_r, b.mu_r);
}

TEST(cli_case_file, DefaultsAreTheCoreDefaults) {
  const cli::CaseDef c = parse_case(kMinimal, "minimal").def;
  const WorldDef w{};
  EXPECT_EQ(c.world.gravity.x, w.gravity.x);
  EXPECT_EQ(c.world.gravity.y, w.gravity.y);
  EXPECT_EQ(c.world.density, w.density);
  EXPECT_FALSE(c.world.periodic_width);
  EXPECT_FALSE(c.world.bottom_wall);
  EXPECT_FALSE(c.world.top_wall);
  EXPECT_FALSE(c.world.top_wall_mass);
  expect_same_law(c.world.bonded_law, ContactLaw{});
  expect_same_law(c.world.unbonded_law, ContactLaw{});
  EXPECT_EQ(c.world.kinetics.delta_c, BondKinetics{}.delta_c);
  EXPECT_EQ(c.world.kinetics.omega, BondKinetics{}.omega);
  EXPECT_EQ(c.world.kinetics.creation, BondKinetics{}.creation);
  const Settings s{};
  EXPECT_EQ(c.world.step.dt, s.step.dt);
  EXPECT_EQ(c.world.solver.tol, s.solver.tol);
  EXPECT_EQ(c.world.solver.tol_max, s.solver.tol_max);
  EXPECT_EQ(c.world.solver.max_iter, s.solver.max_iter);
  EXPECT_EQ(c.world.solver.check_every, s.solver.check_every);
  EXPECT_EQ(c.world.step.verlet_margin, s.step.verlet_margin);
  EXPECT_EQ(c.world.bond.creep_correction, s.bond.creep_correction);
  EXPECT_DOUBLE_EQ(c.stress_scale_pa, 3000.0);  // h * sigma_a of the paper's bonded law
  ASSERT_EQ(c.world.disks.size(), 1u);
  EXPECT_EQ(c.world.disks[0].vx, DiskDef{}.vx);
  EXPECT_EQ(c.world.disks[0].fixed, DiskDef{}.fixed);
  ASSERT_EQ(c.stages.size(), 1u);
  EXPECT_EQ(c.stages[0].kind, "steps");
  EXPECT_FALSE(c.output.every_steps);
}

TEST(cli_case_file, ContactTableSetsBothLaws) {
  const cli::CaseDef c =
      parse_case("[contact]\nh = 0\nsigma_a = 0\nmu_s = 0.5\nmu_r = 0\nbond = \"never\"\n" + kMinimal, "c").def;
  expect_same_law(c.world.bonded_law, c.world.unbonded_law);
  EXPECT_EQ(c.world.bonded_law.mu_s, 0.5);
  EXPECT_EQ(c.world.bonded_law.h, 0.0);
  EXPECT_EQ(c.world.kinetics.creation, BondCreation::Never);
  EXPECT_DOUBLE_EQ(c.stress_scale_pa, 3000.0);  // not the case's own h * sigma_a
}

TEST(cli_case_file, IntegerIsAcceptedForANumber) {
  const cli::CaseDef c = parse_case("[contact]\nmu_s = 1\n[world]\ngravity = [0, -10]\n" + kMinimal, "c").def;
  EXPECT_EQ(c.world.bonded_law.mu_s, 1.0);
  EXPECT_EQ(c.world.gravity.y, -10.0);
}

TEST(cli_case_file, Overrides) {
  const std::string text = kMinimal + "[[disk]]\nx = 1\ny = 0\nr = 0.005\n";
  const cli::CaseDef c = parse_case(text, "c",
                                    {"disk.1.r=0.004", "stage.0.steps=7", "contact.bond=never",
                                     "world.gravity=[0, -9.81]", "solver.dt=1e-5", "solver.dt=2e-5",
                                     "contact.bond=\"always\"", "world.periodic_width = 0.1"})
                             .def;
  EXPECT_EQ(c.world.disks[1].r, 0.004);
  EXPECT_EQ(c.world.disks[0].r, 0.005);
  EXPECT_EQ(c.stages[0].steps, 7);
  EXPECT_EQ(c.world.kinetics.creation, BondCreation::Always);  // the later override wins
  EXPECT_EQ(c.world.gravity.y, -9.81);
  EXPECT_EQ(c.world.step.dt, 2e-5);
  EXPECT_EQ(*c.world.periodic_width, 0.1);
}

TEST(cli_case_file, OverrideRecordedInResolvedCase) {
  const auto loaded = parse_case(kMinimal, "c", {"solver.max_iter=77"});
  EXPECT_NE(loaded.resolved_toml.find("max_iter = 77"), std::string::npos) << loaded.resolved_toml;
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_case(text, "case.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(cli_case_file, MessagesSayWhatWasGivenAndExpected) {
  const std::string dt = error_of("[solver]\ndt = -1\n" + kMinimal);
  EXPECT_NE(dt.find("solver.dt"), std::string::npos) << dt;
  EXPECT_NE(dt.find("-1"), std::string::npos) << dt;
  EXPECT_NE(dt.find("> 0"), std::string::npos) << dt;
  EXPECT_NE(dt.find("case.toml:2"), std::string::npos) << dt;

  const std::string set = error_of(kMinimal, {"solver.dt=-1"});
  EXPECT_NE(set.find("--set solver.dt=-1"), std::string::npos) << set;

  const std::string key = error_of("[contact]\nmus = 1\n" + kMinimal);
  EXPECT_NE(key.find("mu_s"), std::string::npos) << key;  // lists the known keys

  const std::string kind = error_of(kMinimal + "[[stage]]\nkind = \"steps\"\nsteps = 1\nsigma_star = 1\n");
  EXPECT_NE(kind.find("stage[1].sigma_star"), std::string::npos) << kind;
}

// Keys bounded on both sides: both ends are checked by the parser (the core's
// own check would not name the file line) and the message gives the interval.
TEST(cli_case_file, UpperBoundsAreCheckedAndNamed) {
  struct Case { std::string key, bad, interval, good; };
  for (const Case& k : {Case{"warm_start", "1.0001", "in [0, 1]", "1"},
                        Case{"creep_correction", "1.5", "in [0, 1]", "1"},
                        Case{"relax", "2", "in (0, 2)", "1.99"},
                        Case{"threads", "65", "in [1, 64]", "64"}}) {
    const std::string e = error_of("[solver]\n" + k.key + " = " + k.bad + "\n" + kMinimal);
    EXPECT_NE(e.find("solver." + k.key), std::string::npos) << e;
    EXPECT_NE(e.find(k.interval), std::string::npos) << e;
    EXPECT_NE(e.find(" " + k.bad + " (at case.toml:2)"), std::string::npos) << e;  // "got the number 1.5 (at ..."
    EXPECT_EQ(error_of("[solver]\n" + k.key + " = " + k.good + "\n" + kMinimal), "(no error)") << k.key;
  }
  EXPECT_NE(error_of("[solver]\nrelax = 0\n" + kMinimal).find("in (0, 2)"), std::string::npos);
  EXPECT_NE(error_of("[solver]\nwarm_start = -0.1\n" + kMinimal).find("in [0, 1]"), std::string::npos);
}

TEST(cli_case_file, RangeText) {
  EXPECT_EQ(cli::any_value().text(), "");
  EXPECT_EQ(cli::positive().text(), "> 0");
  EXPECT_EQ(cli::at_least(1).text(), ">= 1");
  EXPECT_EQ(cli::fraction().text(), "in [0, 1]");
  EXPECT_EQ(cli::open_between(0, 2).text(), "in (0, 2)");
  EXPECT_EQ((cli::Range{std::nullopt, false, 3.0, true}).text(), "< 3");
  EXPECT_TRUE(cli::fraction().contains(0.0));
  EXPECT_TRUE(cli::fraction().contains(1.0));
  EXPECT_FALSE(cli::fraction().contains(1.0 + 1e-12));
  EXPECT_FALSE(cli::open_between(0, 2).contains(2.0));
  EXPECT_FALSE(cli::open_between(0, 2).contains(0.0));
  EXPECT_EQ(solver_bounds::threads.text(), "in [1, " + std::to_string(kMaxSolverThreads) + "]");
  EXPECT_EQ(cli::at_least(0.25).text(), ">= 0.25");
  EXPECT_EQ((cli::Range{std::nullopt, false, 1e-5, false}).text(), "<= 1e-05");
  EXPECT_FALSE(cli::fraction().contains(std::nan("")));
  EXPECT_FALSE(cli::positive().contains(std::nan("")));
}

// Each end of the parser's and of the core's interval, and just beyond it
// (by 1 for an integer key, by a relative 1e-9 for a number).
std::vector<double> probe_values(const Interval& parser, const Interval& core, bool integer) {
  std::vector<double> values;
  for (const Interval* in : {&parser, &core})
    for (const auto& [end, outward] : {std::pair{in->min, -1.0}, std::pair{in->max, 1.0}}) {
      if (!end) continue;
      values.push_back(*end);
      values.push_back(*end + outward * (integer ? 1.0 : 1e-9 * (1.0 + std::abs(*end))));
    }
  return values;
}

// The parser and the core read one table of solver bounds (types.hpp
// solver_bounds): at each end of each [solver] key's interval, as the parser
// has it and as the core's table has it, and just beyond that end, the parser
// accepts a value exactly when the core's own check (World::set_settings, the
// guard of settings made in code) does.
TEST(cli_case_file, SolverKeysAndTheCoreAgreeAtEveryBound) {
  WorldDef def;
  def.disks.push_back(DiskDef{});
  def.disks[0].r = 0.005;
  World world(def);
  namespace sb = solver_bounds;
  // Where each key's value is, written here apart from the registry.
  using Real = double& (*)(Settings&);
  using Int = int& (*)(Settings&);
#define CEMCD_FIELD(T, group, name) +[](Settings& st) -> T& { return st.group.name; }
  const std::map<std::string, std::pair<Real, Interval>> reals = {
      {"dt", {CEMCD_FIELD(double, step, dt), step_bounds::dt}},
      {"tol", {CEMCD_FIELD(double, solver, tol), sb::tol}},
      {"tol_max", {CEMCD_FIELD(double, solver, tol_max), sb::tol_max}},
      {"relax", {CEMCD_FIELD(double, solver, relax), sb::relax}},
      {"creep_correction", {CEMCD_FIELD(double, bond, creep_correction), bond_bounds::creep_correction}},
      {"extrapolate", {CEMCD_FIELD(double, solver, extrapolate), sb::extrapolate}},
      {"warm_start", {CEMCD_FIELD(double, solver, warm_start), sb::warm_start}},
      {"verlet_margin", {CEMCD_FIELD(double, step, verlet_margin), step_bounds::verlet_margin}},
      {"velocity_tol", {CEMCD_FIELD(double, solver, velocity_tol), sb::velocity_tol}},
      {"proximal_stiffness", {CEMCD_FIELD(double, solver, proximal_stiffness), sb::proximal_stiffness}},
      {"admm_penalty", {CEMCD_FIELD(double, solver, admm_penalty), sb::admm_penalty}},
      {"admm_relaxation", {CEMCD_FIELD(double, solver, admm_relaxation), sb::admm_relaxation}}};
  const std::map<std::string, std::pair<Int, Interval>> integers = {
      {"max_iter", {CEMCD_FIELD(int, solver, max_iter), sb::max_iter}},
      {"check_every", {CEMCD_FIELD(int, solver, check_every), sb::check_every}},
      {"threads", {CEMCD_FIELD(int, solver, threads), sb::threads}},
      {"newton_sweeps", {CEMCD_FIELD(int, solver, newton_sweeps), sb::newton_sweeps}},
      {"newton_max_solves", {CEMCD_FIELD(int, solver, newton_max_solves), sb::newton_max_solves}},
      {"admm_adapt_every", {CEMCD_FIELD(int, solver, admm_adapt_every), sb::admm_adapt_every}},
      {"admm_iterations", {CEMCD_FIELD(int, solver, admm_iterations), sb::admm_iterations}}};
#undef CEMCD_FIELD
  std::vector<const cli::KeySpec*> keys;
  for (const cli::KeySpec* k : cli::KeyRegistry::get().keys_of("solver")) {
    if (k->type != cli::ValueType::String) {
      keys.push_back(k);
      continue;
    }
    // The one string key, solver.method: its choices pass, anything else is refused.
    ASSERT_EQ(k->key, "method") << "a [solver] key this test does not know";
    for (const std::string& choice : k->choices)
      EXPECT_EQ(error_of("[solver]\nmethod = \"" + choice + "\"\n" + kMinimal), "(no error)") << choice;
    EXPECT_NE(error_of("[solver]\nmethod = \"gauss\"\n" + kMinimal), "(no error)");
  }
  ASSERT_EQ(keys.size(), reals.size() + integers.size()) << "a [solver] key this test does not know";
  int probes = 0;
  for (const cli::KeySpec* k : keys) {
    const bool integer = k->type == cli::ValueType::Integer;
    ASSERT_TRUE(integer ? integers.count(k->key) : reals.count(k->key)) << k->key;
    const Interval& core = integer ? integers.at(k->key).second : reals.at(k->key).second;
    EXPECT_TRUE(core.min || core.max) << k->key << " has no bound";
    for (const double v : probe_values(k->range, core, integer)) {
      char text[40];
      std::snprintf(text, sizeof text, integer ? "%.0f" : "%.17g", v);
      const bool parser_accepts = error_of("[solver]\n" + k->key + " = " + text + "\n" + kMinimal) == "(no error)";
      Settings st = settings_of(world.state());
      if (integer)
        integers.at(k->key).first(st) = static_cast<int>(v);
      else
        reals.at(k->key).first(st) = v;
      bool core_accepts = true;
      try {
        world.set_settings(st);
      } catch (const InputError&) {
        core_accepts = false;
      }
      EXPECT_EQ(parser_accepts, core_accepts) << "solver." << k->key << " = " << text;
      EXPECT_EQ(core_accepts, core.contains(v)) << "solver." << k->key << " = " << text;
      ++probes;
    }
  }
  EXPECT_GE(probes, 4 * static_cast<int>(keys.size()));  // one end at least, from each side, probed twice
}

// As above for the signed numbers of [world] and [contact] (types.hpp
// world_bounds, law_bounds, kinetics_bounds): at and just beyond each end,
// the parser accepts a value exactly when building a World with it does (no
// disks, so that periodic_width meets only its sign check). The other law
// tables ([construction], [initial], [residual]) must carry the same
// intervals as [contact]'s law keys.
TEST(cli_case_file, WorldAndContactKeysAndTheCoreAgreeAtEveryBound) {
  using Set = void (*)(WorldDef&, double);
  struct Probe {
    Interval core;
    Set set;
  };
  const std::map<std::string, Probe> probes = {
      {"world.density", {world_bounds::density, [](WorldDef& d, double v) { d.density = v; }}},
      {"world.periodic_width", {world_bounds::periodic_width, [](WorldDef& d, double v) { d.periodic_width = v; }}},
      {"world.top_wall_mass", {world_bounds::top_wall_mass, [](WorldDef& d, double v) { d.top_wall_mass = v; }}},
      {"contact.h", {law_bounds::h, [](WorldDef& d, double v) { d.bonded_law.h = v; }}},
      {"contact.sigma_a", {law_bounds::sigma_a, [](WorldDef& d, double v) { d.bonded_law.sigma_a = v; }}},
      {"contact.mu_s", {law_bounds::mu_s, [](WorldDef& d, double v) { d.unbonded_law.mu_s = v; }}},
      {"contact.mu_r", {law_bounds::mu_r, [](WorldDef& d, double v) { d.unbonded_law.mu_r = v; }}},
      {"contact.delta_c", {kinetics_bounds::delta_c, [](WorldDef& d, double v) { d.kinetics.delta_c = v; }}},
      {"contact.omega", {kinetics_bounds::omega, [](WorldDef& d, double v) { d.kinetics.omega = v; }}}};
  const auto same = [](const Interval& a, const Interval& b) {
    return a.min == b.min && a.min_exclusive == b.min_exclusive && a.max == b.max &&
           a.max_exclusive == b.max_exclusive;
  };
  int probed = 0;
  for (const auto& [name, probe] : probes) {
    const std::string table = name.substr(0, name.find('.'));
    const std::string key = name.substr(name.find('.') + 1);
    const cli::KeySpec* spec = cli::KeyRegistry::get().find_key(table, key);
    ASSERT_NE(spec, nullptr) << name;
    EXPECT_TRUE(probe.core.min || probe.core.max) << name << " has no bound";
    for (const double v : probe_values(spec->range, probe.core, false)) {
      char text[40];
      std::snprintf(text, sizeof text, "%.17g", v);
      const bool parser_accepts = error_of("[" + table + "]\n" + key + " = " + text + "\n" + kMinimal) == "(no error)";
      WorldDef def;
      probe.set(def, v);
      bool core_accepts = true;
      try {
        World world(def);
      } catch (const InputError&) {
        core_accepts = false;
      }
      EXPECT_EQ(parser_accepts, core_accepts) << name << " = " << text;
      EXPECT_EQ(core_accepts, probe.core.contains(v)) << name << " = " << text;
      ++probed;
    }
  }
  EXPECT_GE(probed, 4 * static_cast<int>(probes.size()));
  for (const std::string table : {"construction", "initial", "residual"})
    for (const std::string key : {"h", "sigma_a", "mu_s", "mu_r"}) {
      const cli::KeySpec* spec = cli::KeyRegistry::get().find_key(table, key);
      ASSERT_NE(spec, nullptr) << table << "." << key;
      EXPECT_TRUE(same(spec->range, probes.at("contact." + key).core)) << table << "." << key;
    }
}

// Settings made in code after construction meet the same checks: a law or
// bond kinetics outside its interval is refused and leaves the world as it was.
TEST(cli_case_file, LawsAndKineticsSetLaterAreChecked) {
  WorldDef def;
  World world(def);
  ContactLaw bad;
  bad.mu_s = -0.1;
  EXPECT_THROW(world.set_laws(bad, ContactLaw{}), InputError);
  EXPECT_THROW(world.set_laws(ContactLaw{}, bad), InputError);
  EXPECT_EQ(world.state().unbonded_law.mu_s, ContactLaw{}.mu_s);
  BondKinetics k;
  k.omega = 0.0;
  try {
    world.set_kinetics(k);
    ADD_FAILURE() << "omega = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "contact.omega");
    EXPECT_NE(std::string(e.what()).find("> 0"), std::string::npos) << e.what();
  }
  EXPECT_EQ(world.state().kinetics.omega, BondKinetics{}.omega);
  k = BondKinetics{};
  k.delta_c = std::nan("");
  EXPECT_THROW(world.set_kinetics(k), InputError);
}

TEST(cli_case_file, ProtocolDefaultsAreTheCoreDefaults) {
  const cli::CaseDef c = parse_case("[sample]\n[[stage]]\nkind = \"aggregate\"\n[[stage]]\nkind = \"shear\"\n"
                                    "sigma_star = 0.02\n",
                                    "protocol")
                             .def;
  ASSERT_TRUE(c.sample);
  const SampleDef sd{};
  EXPECT_EQ(c.sample->n, sd.n);
  EXPECT_EQ(c.sample->seed, sd.seed);
  EXPECT_EQ(c.sample->d_mean, sd.d_mean);
  EXPECT_EQ(c.sample->d_min, sd.d_min);
  EXPECT_EQ(c.sample->d_max, sd.d_max);
  EXPECT_EQ(c.sample->spacing, sd.spacing);
  EXPECT_EQ(c.sample->v_max, sd.v_max);
  EXPECT_EQ(c.world.disks.size(), static_cast<std::size_t>(sd.n));  // generated
  ASSERT_TRUE(c.world.periodic_width && c.world.bottom_wall && c.world.top_wall);
  const ProtocolLaws laws{};
  expect_same_law(c.laws.construction, laws.construction);
  expect_same_law(c.laws.initial, laws.initial);
  expect_same_law(c.laws.residual, laws.residual);
  EXPECT_EQ(c.laws.stress_scale, laws.stress_scale);
  EXPECT_EQ(c.laws.stress_scale, laws.initial.h * laws.initial.sigma_a);
  EXPECT_EQ(c.laws.d_mean, sd.d_mean);
  ASSERT_EQ(c.stages.size(), 2u);
  const StageSpec spec{};
  EXPECT_EQ(c.stages[0].spec.kind, StageKind::Aggregate);
  EXPECT_EQ(c.stages[0].spec.ke_ratio, spec.ke_ratio);
  EXPECT_EQ(c.stages[0].spec.max_time, spec.max_time);
  EXPECT_EQ(c.stages[0].spec.dt, spec.dt);
  EXPECT_EQ(c.stages[1].spec.kind, StageKind::Shear);
  EXPECT_EQ(c.stages[1].spec.sigma_star, 0.02);
  EXPECT_EQ(c.stages[1].spec.gamma_max, spec.gamma_max);
  EXPECT_EQ(c.stages[1].spec.rate, spec.rate);
  EXPECT_EQ(c.output.checkpoint_every, 2000);
  EXPECT_EQ(c.output.vtk_every, 0);
  EXPECT_FALSE(c.output.layer_height_m);
}

TEST(cli_case_file, ProtocolTablesAndStageKeys) {
  const cli::CaseDef c = parse_case(
      "[sample]\nn = 9\nseed = 7\nd_mean = 0.02\n[construction]\nmu_s = 0.5\n[initial]\nmu_r = 0.1\n"
      "[residual]\nmu_s = 0.2\n[world]\nstress_scale = 1000\n"
      "[[stage]]\nkind = \"densify\"\nsigma_star = 0.1\nspeed_tol = 0.01\nforce_tol = 0.02\nwindow_steps = 7\n"
      "max_time = 5\ndt = 1e-3\n[[stage]]\nkind = \"shear\"\nsigma_star = -0.1\ngamma_max = 0.5\nrate = 0.02\n"
      "step_fraction = 0.01\n[output]\nlayer_height = 0.03\ncheckpoint_every = 0\nvtk_every = 10\n",
      "protocol")
                             .def;
  EXPECT_EQ(c.world.disks.size(), 9u);
  EXPECT_EQ(c.laws.construction.mu_s, 0.5);
  EXPECT_EQ(c.laws.initial.mu_r, 0.1);
  EXPECT_EQ(c.laws.residual.mu_s, 0.2);
  EXPECT_EQ(c.laws.stress_scale, 1000.0);
  EXPECT_EQ(c.laws.d_mean, 0.02);
  const StageSpec& d = c.stages[0].spec;
  EXPECT_EQ(d.sigma_star, 0.1);
  EXPECT_EQ(d.speed_tol, 0.01);
  EXPECT_EQ(d.force_tol, 0.02);
  EXPECT_EQ(d.window_steps, 7);
  EXPECT_EQ(d.max_time, 5.0);
  EXPECT_EQ(d.dt, 1e-3);
  const StageSpec& s = c.stages[1].spec;
  EXPECT_EQ(s.sigma_star, -0.1);
  EXPECT_EQ(s.gamma_max, 0.5);
  EXPECT_EQ(s.rate, 0.02);
  EXPECT_EQ(s.step_fraction, 0.01);
  EXPECT_EQ(c.output.layer_height_m, 0.03);
  EXPECT_EQ(c.output.checkpoint_every, 0);
  EXPECT_EQ(c.output.vtk_every, 10);
  // The same sample from the same seed; another from another.
  const std::string base = "[sample]\nn = 9\n[[stage]]\nkind = \"aggregate\"\n";
  const auto a = parse_case(base, "a").def, b = parse_case(base, "b").def,
             other = parse_case(base, "o", {"sample.seed=2"}).def;
  EXPECT_EQ(a.world.disks[3].x, b.world.disks[3].x);
  EXPECT_EQ(a.world.disks[3].r, b.world.disks[3].r);
  EXPECT_NE(a.world.disks[3].r, other.world.disks[3].r);
}

TEST(cli_case_file, EveryStageKindHasARunner) {
  for (const auto& k : cli::KeyRegistry::get().stage_kinds())
    EXPECT_TRUE(cli::stage_runners().count(k.name)) << k.name;
  for (const auto& [name, kind] : cli::stage_runners())
    EXPECT_TRUE(cli::KeyRegistry::get().find_stage_kind(name)) << name;
}

TEST(cli_case_file, EveryKeyHasUnitMeaningAndSetter) {
  for (const auto& k : cli::KeyRegistry::get().keys()) {
    EXPECT_TRUE(cli::KeyRegistry::get().find_table(k.table)) << k.table;
    EXPECT_FALSE(k.unit.empty()) << k.key;
    EXPECT_FALSE(k.meaning.empty()) << k.key;
    EXPECT_FALSE(k.default_text.empty()) << k.key;
    EXPECT_TRUE(static_cast<bool>(k.set)) << k.key;
  }
}

}  // namespace
}  // namespace cemcd::test
