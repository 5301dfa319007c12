// The registry of case-file keys (see keys.hpp). Defaults are read from
// default-constructed core structs, never repeated here as literals.
#include "keys.hpp"

#include "cemcd/solver_settings.hpp"

#include <algorithm>
#include <climits>

#include <fmt/format.h>

namespace cemcd::cli {
namespace {

// --- value accessors for setters (types are checked by the parser) ---
double number(const KeyValue& v) { return std::get<double>(v); }
bool boolean(const KeyValue& v) { return std::get<bool>(v); }
const std::string& text(const KeyValue& v) { return std::get<std::string>(v); }
Vec2 vector2(const KeyValue& v) { return std::get<Vec2>(v); }
int small_integer(const KeyValue& v) {
  const std::int64_t i = std::get<std::int64_t>(v);
  if (i > INT_MAX) throw ValueRejected(fmt::format("an integer <= {}", INT_MAX));
  return static_cast<int>(i);
}
std::int64_t integer(const KeyValue& v) { return std::get<std::int64_t>(v); }

std::string show(double v) { return fmt::format("{}", v); }
std::string show(int v) { return fmt::format("{}", v); }
std::string show(bool v) { return v ? "true" : "false"; }
std::string show(Vec2 v) { return fmt::format("[{}, {}]", v.x, v.y); }

// --- [contact] bond ---
const char* bond_name(BondCreation c) {
  switch (c) {
    case BondCreation::Never: return "never";
    case BondCreation::Touching: return "touching";
    case BondCreation::Always: return "always";
  }
  return "?";
}
BondCreation bond_from_name(const std::string& name) {
  if (name == "never") return BondCreation::Never;
  if (name == "always") return BondCreation::Always;
  return BondCreation::Touching;  // "touching"; other names are refused by `choices`
}

// --- [contact] rupture ---
const char* rupture_name(BondRupture r) {
  return r == BondRupture::Plastic ? "plastic" : "displacement";
}

// Which ContactLaw(s) of a case a law table writes: [contact] writes both the
// bonded and the unbonded law of "steps" stages (an unbonded contact gets
// f_a = 0 from the core whatever h and sigma_a); [construction], [initial]
// and [residual] write the protocol's laws (ProtocolLaws).
using LawSelector = std::vector<ContactLaw*> (*)(CaseDef&);
std::vector<ContactLaw*> contact_laws(CaseDef& c) { return {&c.world.bonded_law, &c.world.unbonded_law}; }
std::vector<ContactLaw*> construction_law(CaseDef& c) { return {&c.laws.construction}; }
std::vector<ContactLaw*> initial_law(CaseDef& c) { return {&c.laws.initial}; }
std::vector<ContactLaw*> residual_law(CaseDef& c) { return {&c.laws.residual}; }

template <class F>
KeySetter law_setter(LawSelector select, F f) {
  return [select, f](CaseDef& c, std::size_t, const KeyValue& v) {
    for (ContactLaw* law : select(c)) f(*law, v);
  };
}

// The keys of the contact law (h, sigma_a, mu_s, mu_r) in `table`, with the
// defaults of `defaults`.
void add_law_keys(std::vector<KeySpec>& keys, const std::string& table, const ContactLaw& defaults,
                  LawSelector select) {
  using T = ValueType;
  keys.push_back({table, "h", T::Number, "dimensionless", show(defaults.h), false, law_bounds::h, {}, {},
                  "bond width / l (f_a = h l sigma_a)",
                  law_setter(select, [](ContactLaw& l, const KeyValue& v) { l.h = number(v); })});
  keys.push_back({table, "sigma_a", T::Number, "Pa", show(defaults.sigma_a), false, law_bounds::sigma_a, {}, {},
                  "tensile strength of the cement",
                  law_setter(select, [](ContactLaw& l, const KeyValue& v) { l.sigma_a = number(v); })});
  keys.push_back({table, "mu_s", T::Number, "dimensionless", show(defaults.mu_s), false, law_bounds::mu_s, {}, {},
                  "sliding friction coefficient",
                  law_setter(select, [](ContactLaw& l, const KeyValue& v) { l.mu_s = number(v); })});
  keys.push_back({table, "mu_r", T::Number, "dimensionless", show(defaults.mu_r), false, law_bounds::mu_r, {}, {},
                  "rolling friction coefficient (|M| <= mu_r l (f_n + f_a))",
                  law_setter(select, [](ContactLaw& l, const KeyValue& v) { l.mu_r = number(v); })});
}

// Element `index` of the disks; the parser creates them in file order.
DiskDef& disk(CaseDef& c, std::size_t index) {
  if (c.world.disks.size() <= index) c.world.disks.resize(index + 1);
  return c.world.disks[index];
}
SampleDef& sample(CaseDef& c) {
  if (!c.sample) c.sample.emplace();
  return *c.sample;
}
StageDef& stage(CaseDef& c, std::size_t index) {
  if (c.stages.size() <= index) c.stages.resize(index + 1);
  return c.stages[index];
}

std::vector<TableSpec> make_tables() {
  return {
      {"world", false, "the box: gravity, density, x-periodicity, walls, stress scale"},
      {"contact", false, "contact law and bond kinetics of \"steps\" stages (bonded and unbonded contacts)"},
      {"solver", false, "time step and NLGS settings"},
      {"disk", true, "one disk; repeated; ids are 0, 1, 2 ... in file order (or a [sample])"},
      {"sample", false, "a generated sample instead of [[disk]]: random grid in a periodic box between two walls "
                 "(or from = an earlier run's final state)"},
      {"construction", false, "contact law of the aggregate and densify stages (all contacts, bonds form)"},
      {"initial", false, "contact law given to every contact at the start of the test (confine/shear)"},
      {"residual", false, "contact law of broken bonds and new contacts during the test (no new bond)"},
      {"stage", true, "one stage; repeated; run in file order (at least one)"},
      {"output", false, "what is written: series.csv rows, profile.csv layers, checkpoints, VTK frames"},
  };
}

std::vector<StageKindSpec> make_stage_kinds() {
  return {
      {"steps", "run a fixed number of time steps with the [contact] law"},
      {"aggregate", "no gravity, [construction] law, bonds form, top wall held: until the kinetic energy vanishes"},
      {"densify", "[construction] law, bonds form, top wall under sigma_star: until equilibrium"},
      {"confine", "[initial] law on every contact (first test stage), top wall under sigma_star: until equilibrium"},
      {"shear", "top wall moved at v_wall under sigma_star, wall-touching disks attached: up to gamma_max"},
  };
}

std::vector<KeySpec> make_keys(const std::vector<StageKindSpec>& stage_kinds) {
  const WorldDef world{};
  const ContactLaw law{};
  const BondKinetics kinetics{};
  const Settings settings{};
  const DiskDef disk_defaults{};
  const CaseDef case_defaults{};
  const SampleDef sample_defaults{};
  const ProtocolLaws laws_defaults{};
  const StageSpec spec_defaults{};
  using T = ValueType;
  std::vector<std::string> kind_names;
  for (const auto& k : stage_kinds) kind_names.push_back(k.name);

  std::vector<KeySpec> keys;
  auto add = [&keys](KeySpec k) { keys.push_back(std::move(k)); };

  // [world]
  add({"world", "gravity", T::Vector2, "m/s^2", show(world.gravity), false, any_value(), {}, {},
       "gravity acceleration [gx, gy]",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.world.gravity = vector2(v); }});
  add({"world", "density", T::Number, "kg/m^3", show(world.density), false, world_bounds::density, {}, {},
       "disk density (mass per unit thickness m = rho pi r^2)",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.world.density = number(v); }});
  add({"world", "periodic_width", T::Number, "m", "none", false, world_bounds::periodic_width, {}, {},
       "periodic in x over [0, width); omit for no periodicity",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.world.periodic_width = number(v); }});
  add({"world", "bottom_wall", T::Number, "m", "none", false, any_value(), {}, {},
       "y of a fixed flat wall below the disks; omit for none",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.world.bottom_wall = number(v); }});
  add({"world", "top_wall", T::Number, "m", "none", false, any_value(), {}, {},
       "y of a flat wall above the disks (fixed unless a stage drives it); omit for none",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.world.top_wall = number(v); }});
  add({"world", "top_wall_mass", T::Number, "kg/m", "rho*width*<d>", false, world_bounds::top_wall_mass, {}, {},
       "mass of the top wall when stress-controlled (default: one layer of disks)",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.world.top_wall_mass = number(v); }});
  add({"world", "stress_scale", T::Number, "Pa", show(case_defaults.stress_scale_pa), false,
       non_negative(), {}, {},
       "scale of p*, q*, sigma* (default: h*sigma_a of the paper's initial law, whatever the case's laws); "
       "0: no p*, q*",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.stress_scale_pa = number(v); }});

  // [contact]
  add_law_keys(keys, "contact", law, contact_laws);
  add({"contact", "delta_c", T::Number, "dimensionless", show(kinetics.delta_c), false, kinetics_bounds::delta_c,
       {}, {}, "bond creation gap / l",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.world.kinetics.delta_c = number(v); }});
  add({"contact", "omega", T::Number, "dimensionless", show(kinetics.omega), false, kinetics_bounds::omega,
       {}, {}, "radius of the bond rupture zone / l",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.world.kinetics.omega = number(v); }});
  add({"contact", "bond", T::String, "-", bond_name(kinetics.creation), false, any_value(),
       {"touching", "always", "never"}, {},
       "touching: pairs within delta_c at the start are bonded; always: also new ones; never",
       [](CaseDef& c, std::size_t, const KeyValue& v) {
         c.world.kinetics.creation = bond_from_name(text(v));
       }});
  add({"contact", "rupture", T::String, "-", rupture_name(kinetics.rupture), false, any_value(),
       {"displacement", "plastic"}, {},
       "what breaks a bond: displacement: its point's motion out of Omega (the paper's rule); plastic: only the motion "
       "in steps at a threshold (opening, sliding, rolling), not a sticking bond's NLGS creep",
       [](CaseDef& c, std::size_t, const KeyValue& v) {
         c.world.kinetics.rupture = text(v) == "plastic" ? BondRupture::Plastic : BondRupture::Displacement;
       }});

  // [solver]: one key per entry of the core's table (cemcd/solver_settings.hpp).
  for (const SolverSettingSpec& spec : solver_setting_specs()) {
    KeySpec k{"solver", spec.key, T::Number, spec.unit, solver_setting_text(settings, spec), false, spec.bounds, {}, {},
              spec.meaning, {}};
    switch (spec.type) {
      case SolverSettingSpec::Type::Number:
        k.set = [p = &spec](CaseDef& c, std::size_t, const KeyValue& v) {
          Settings st = settings_of(c.world);  // the setting's group, whichever it is
          setting_number(st, *p) = number(v);
          set_settings(c.world, st);
        };
        break;
      case SolverSettingSpec::Type::Integer:
        k.type = T::Integer;
        k.set = [p = spec.integer](CaseDef& c, std::size_t, const KeyValue& v) {
          c.world.solver.*p = small_integer(v);  // integers are all the solver's own
        };
        break;
      case SolverSettingSpec::Type::Method:
        k.type = T::String;
        k.range = any_value();
        k.choices = solver_method_names();
        k.set = [key = std::string(spec.key)](CaseDef& c, std::size_t, const KeyValue& v) {
          Settings st = settings_of(c.world);
          set_solver_setting(st, key, text(v));
          set_settings(c.world, st);
        };
        break;
    }
    add(std::move(k));
  }

  // [[disk]]
  add({"disk", "x", T::Number, "m", "required", true, any_value(), {}, {}, "centre, x",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).x = number(v); }});
  add({"disk", "y", T::Number, "m", "required", true, any_value(), {}, {}, "centre, y",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).y = number(v); }});
  add({"disk", "r", T::Number, "m", "required", true, positive(), {}, {}, "radius",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).r = number(v); }});
  add({"disk", "theta", T::Number, "rad", show(disk_defaults.theta), false, any_value(), {}, {},
       "angle (counterclockwise)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).theta = number(v); }});
  add({"disk", "vx", T::Number, "m/s", show(disk_defaults.vx), false, any_value(), {}, {},
       "initial velocity, x",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).vx = number(v); }});
  add({"disk", "vy", T::Number, "m/s", show(disk_defaults.vy), false, any_value(), {}, {},
       "initial velocity, y",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).vy = number(v); }});
  add({"disk", "w", T::Number, "rad/s", show(disk_defaults.w), false, any_value(), {}, {},
       "initial angular velocity (counterclockwise)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).w = number(v); }});
  add({"disk", "fixed", T::Boolean, "-", show(disk_defaults.fixed), false, any_value(), {}, {},
       "true: the disk never moves",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).fixed = boolean(v); }});
  add({"disk", "fx", T::Number, "N/m", show(disk_defaults.fx), false, any_value(), {}, {},
       "constant external force, x",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).fx = number(v); }});
  add({"disk", "fy", T::Number, "N/m", show(disk_defaults.fy), false, any_value(), {}, {},
       "constant external force, y",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).fy = number(v); }});
  add({"disk", "torque", T::Number, "N", show(disk_defaults.torque), false, any_value(), {}, {},
       "constant external torque (counterclockwise)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { disk(c, i).torque = number(v); }});

  // [sample]
  add({"sample", "n", T::Integer, "disks", show(sample_defaults.n), false, at_least(1), {}, {},
       "number of disks (grid of ceil(sqrt n) columns)",
       [](CaseDef& c, std::size_t, const KeyValue& v) { sample(c).n = small_integer(v); }});
  add({"sample", "seed", T::Integer, "-", fmt::format("{}", sample_defaults.seed), false, non_negative(), {}, {},
       "random seed (same seed, same sample)",
       [](CaseDef& c, std::size_t, const KeyValue& v) {
         sample(c).seed = static_cast<std::uint64_t>(integer(v));
       }});
  add({"sample", "d_mean", T::Number, "m", show(sample_defaults.d_mean), false, positive(), {}, {},
       "mean diameter <d>",
       [](CaseDef& c, std::size_t, const KeyValue& v) { sample(c).d_mean = number(v); }});
  add({"sample", "d_min", T::Number, "dimensionless", show(sample_defaults.d_min), false, positive(), {}, {},
       "smallest diameter / <d> (diameters uniform in [d_min, d_max] <d>)",
       [](CaseDef& c, std::size_t, const KeyValue& v) { sample(c).d_min = number(v); }});
  add({"sample", "d_max", T::Number, "dimensionless", show(sample_defaults.d_max), false, positive(), {}, {},
       "largest diameter / <d>",
       [](CaseDef& c, std::size_t, const KeyValue& v) { sample(c).d_max = number(v); }});
  add({"sample", "spacing", T::Number, "dimensionless", show(sample_defaults.spacing), false, positive(), {}, {},
       "grid spacing / <d> (>= d_max)",
       [](CaseDef& c, std::size_t, const KeyValue& v) { sample(c).spacing = number(v); }});
  add({"sample", "v_max", T::Number, "m/s", show(sample_defaults.v_max), false, non_negative(), {}, {},
       "largest initial speed (uniform in [0, v_max], random direction)",
       [](CaseDef& c, std::size_t, const KeyValue& v) { sample(c).v_max = number(v); }});

  add({"sample", "from", T::String, "-", "none", false, any_value(), {}, {},
       "start from the final state of an earlier run: its output folder (DIR/checkpoint.bin; relative to the "
       "case file or absolute); then the only key of [sample]",
       [](CaseDef& c, std::size_t, const KeyValue& v) {
         if (text(v).empty()) throw ValueRejected("a folder name (not empty)");
         sample(c);
         c.sample_from = text(v);
       }});

  // [construction], [initial], [residual]
  add_law_keys(keys, "construction", laws_defaults.construction, construction_law);
  add_law_keys(keys, "initial", laws_defaults.initial, initial_law);
  add_law_keys(keys, "residual", laws_defaults.residual, residual_law);

  // [[stage]]
  add({"stage", "kind", T::String, "-", "required", true, any_value(), kind_names, {},
       "what the stage does (see the stage kinds below)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).kind = text(v); }});
  add({"stage", "steps", T::Integer, "steps", "required", true, non_negative(), {}, {"steps"},
       "number of time steps to run",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).steps = integer(v); }});
  const std::vector<std::string> wall_kinds = {"densify", "confine", "shear"};
  const std::vector<std::string> protocol_kinds = {"aggregate", "densify", "confine", "shear"};
  const std::vector<std::string> equilibrium_kinds = {"densify", "confine"};
  add({"stage", "sigma_star", T::Number, "dimensionless", "required", true, any_value(), {}, wall_kinds,
       "stress on the top wall / stress_scale (negative: the wall pulls)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.sigma_star = number(v); }});
  add({"stage", "gamma_max", T::Number, "dimensionless", show(spec_defaults.gamma_max), false, positive(), {},
       {"shear"}, "stop at this shear strain x_wall / y_wall (from the stage start)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.gamma_max = number(v); }});
  add({"stage", "rate", T::Number, "dimensionless", show(spec_defaults.rate), false, positive(), {}, {"shear"},
       "v_wall = rate sqrt(sigma_ref / rho), sigma_ref = max(|sigma_wall|, 0.02 stress_scale)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.rate = number(v); }});
  add({"stage", "max_height_ratio", T::Number, "dimensionless",
       fmt::format("{} if tension", kDefaultTornHeightRatio), false, positive(), {},
       {"confine", "shear"},
       "stop once the top wall's height above the bottom wall exceeds this times its height at the stage start "
       "(a sample torn under tension); flagged torn in summary.json (unset: the default where sigma_star < 0, "
       "else no bound)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.max_height_ratio = number(v); }});
  add({"stage", "max_time", T::Number, "s", fmt::format("{} dt", kDefaultMaxSteps), false, positive(), {},
       protocol_kinds,
       "simulated time at most; then the stage stops, flagged timed_out in summary.json (unset: aggregate, "
       "densify and confine stop after that many steps, so that a criterion never met still ends; shear: no "
       "bound)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.max_time = number(v); }});
  add({"stage", "dt", T::Number, "s", "rule", false, positive(), {}, protocol_kinds,
       "time step; default: the rule dt = step_fraction <d> / v_ref (shear: / v_wall)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.dt = number(v); }});
  add({"stage", "step_fraction", T::Number, "dimensionless", "by_kind", false, positive(), {}, protocol_kinds,
       fmt::format("displacement per step at the reference speed / <d> (default: aggregate {}, densify {}, "
                   "confine {}, shear {})",
                   default_step_fraction(StageKind::Aggregate), default_step_fraction(StageKind::Densify),
                   default_step_fraction(StageKind::Confine), default_step_fraction(StageKind::Shear)),
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.step_fraction = number(v); }});
  add({"stage", "ke_ratio", T::Number, "dimensionless", show(spec_defaults.ke_ratio), false, positive(), {},
       {"aggregate"}, "at rest once the kinetic energy is below ke_ratio times its value at the stage start",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.ke_ratio = number(v); }});
  add({"stage", "speed_tol", T::Number, "dimensionless", show(spec_defaults.speed_tol), false, positive(), {},
       equilibrium_kinds,
       "equilibrium: rms disk speed and wall speed below speed_tol v_ref, v_ref = sqrt(sigma_ref / rho)",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.speed_tol = number(v); }});
  add({"stage", "force_tol", T::Number, "dimensionless", show(spec_defaults.force_tol), false, positive(), {},
       equilibrium_kinds, "equilibrium: |wall force - sigma_wall width| below force_tol sigma_ref width",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.force_tol = number(v); }});
  add({"stage", "window_steps", T::Integer, "steps", show(spec_defaults.window_steps), false, at_least(1), {},
       equilibrium_kinds, "equilibrium: the criterion holds for this many consecutive steps",
       [](CaseDef& c, std::size_t i, const KeyValue& v) { stage(c, i).spec.window_steps = small_integer(v); }});

  // [output]
  add({"output", "every", T::Integer, "steps", "by_kind", false, at_least(1), {}, {},
       "a series.csv row every this many steps of a stage, and at each stage's end (default: steps 1; "
       "aggregate, densify, confine 100; shear: every 0.005 of gamma)",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.output.every_steps = integer(v); }});
  add({"output", "every_step_to_gamma", T::Number, "dimensionless", "0", false, non_negative(), {}, {},
       "shear stages: a series.csv row every step while the stage's gamma is below this (a peak within the "
       "first steps falls between rows of every 0.005 of gamma); 0: none",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.output.every_step_to_gamma = number(v); }});
  add({"output", "layer_height", T::Number, "m", "<d>", false, positive(), {}, {},
       "layer height of profile.csv and of the shear band",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.output.layer_height_m = number(v); }});
  add({"output", "checkpoint_every", T::Integer, "steps", fmt::format("{}", case_defaults.output.checkpoint_every),
       false, non_negative(), {}, {},
       "checkpoint.bin every this many steps and at each stage's end (for --resume); 0: none",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.output.checkpoint_every = integer(v); }});
  add({"output", "vtk_every", T::Integer, "steps", fmt::format("{}", case_defaults.output.vtk_every), false,
       non_negative(), {}, {},
       "VTK frames vtk/disks_STEP.vtp, vtk/contacts_STEP.vtp every this many steps; 0: at each stage's end only",
       [](CaseDef& c, std::size_t, const KeyValue& v) { c.output.vtk_every = integer(v); }});
  return keys;
}

std::string short_type_name(const KeySpec& k) {
  switch (k.type) {
    case ValueType::Number: return "number";
    case ValueType::Integer: return "integer";
    case ValueType::Boolean: return "boolean";
    case ValueType::String: return "string";
    case ValueType::Vector2: return "[x, y]";
  }
  return "?";
}

}  // namespace

std::string type_name(ValueType type) {
  switch (type) {
    case ValueType::Number: return "number";
    case ValueType::Integer: return "integer";
    case ValueType::Boolean: return "boolean";
    case ValueType::String: return "string";
    case ValueType::Vector2: return "[x, y] of two numbers";
  }
  return "?";
}

std::string join(const std::vector<std::string>& names, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += separator;
    out += names[i];
  }
  return out;
}

KeyRegistry::KeyRegistry(std::vector<TableSpec> tables, std::vector<KeySpec> keys,
                         std::vector<StageKindSpec> stage_kinds)
    : tables_(std::move(tables)), keys_(std::move(keys)), stage_kinds_(std::move(stage_kinds)) {}

const KeyRegistry& KeyRegistry::get() {
  static const KeyRegistry registry = [] {
    auto kinds = make_stage_kinds();
    auto keys = make_keys(kinds);
    return KeyRegistry(make_tables(), std::move(keys), std::move(kinds));
  }();
  return registry;
}

const TableSpec* KeyRegistry::find_table(std::string_view name) const {
  for (const auto& t : tables_)
    if (t.name == name) return &t;
  return nullptr;
}

const KeySpec* KeyRegistry::find_key(std::string_view table, std::string_view key) const {
  for (const auto& k : keys_)
    if (k.table == table && k.key == key) return &k;
  return nullptr;
}

const StageKindSpec* KeyRegistry::find_stage_kind(std::string_view name) const {
  for (const auto& s : stage_kinds_)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<const KeySpec*> KeyRegistry::keys_of(std::string_view table) const {
  std::vector<const KeySpec*> out;
  for (const auto& k : keys_)
    if (k.table == table) out.push_back(&k);
  return out;
}

std::vector<const KeySpec*> KeyRegistry::stage_keys_of(std::string_view kind) const {
  std::vector<const KeySpec*> out;
  for (const auto& k : keys_) {
    if (k.table != "stage") continue;
    if (k.stage_kinds.empty() ||
        std::find(k.stage_kinds.begin(), k.stage_kinds.end(), kind) != k.stage_kinds.end())
      out.push_back(&k);
  }
  return out;
}

std::string KeyRegistry::help_text() const {
  std::string out =
      "Case-file keys (TOML; SI units; an integer is accepted for a number):\n"
      "  key              type     unit           default        meaning\n";
  for (const auto& t : tables_) {
    out += fmt::format("\n{}  {}\n", t.is_array ? "[[" + t.name + "]]" : "[" + t.name + "]", t.meaning);
    for (const KeySpec* k : keys_of(t.name)) {
      std::string meaning = k->meaning;
      if (const std::string r = k->range.text(); !r.empty()) meaning += " (" + r + ")";
      if (!k->choices.empty()) meaning += " (one of: " + join(k->choices, " | ") + ")";
      if (!k->stage_kinds.empty()) meaning += " [kinds: " + join(k->stage_kinds) + "]";
      out += fmt::format("  {:<16} {:<8} {:<14} {:<14} {}\n", k->key, short_type_name(*k), k->unit,
                         k->default_text, meaning);
    }
  }
  out += "\nStage kinds (stage.kind):\n";
  for (const auto& s : stage_kinds_) out += fmt::format("  {:<16} {}\n", s.name, s.meaning);
  out +=
      "\nOverride any key with --set table.key=value (value in TOML syntax; a bare word is\n"
      "taken as a string), an element of [[disk]] or [[stage]] with --set disk.3.r=0.004.\n";
  return out;
}

}  // namespace cemcd::cli
