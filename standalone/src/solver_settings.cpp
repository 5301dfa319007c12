// The table of solver settings (cemcd/solver_settings.hpp).
#include "cemcd/solver_settings.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace cemcd {
namespace {

using T = SolverSettingSpec::Type;
namespace sb = solver_bounds;
namespace stb = step_bounds;
namespace bb = bond_bounds;

using G = SettingGroup;

SolverSettingSpec spec(const char* key, T type, const char* unit, Interval bounds, const char* expected,
                       const char* meaning, std::uint32_t since) {
  SolverSettingSpec s;
  s.key = key;
  s.type = type;
  s.unit = unit;
  s.bounds = bounds;
  s.expected = expected;
  s.meaning = meaning;
  s.since = since;
  return s;
}

// One constructor per kind of field: the member pointer says the group.
SolverSettingSpec number(const char* key, const char* unit, Interval bounds, const char* expected,
                         const char* meaning, std::uint32_t since, double StepSettings::*field) {
  SolverSettingSpec s = spec(key, T::Number, unit, bounds, expected, meaning, since);
  s.group = G::Step;
  s.step_number = field;
  return s;
}
SolverSettingSpec number(const char* key, const char* unit, Interval bounds, const char* expected,
                         const char* meaning, std::uint32_t since, double BondSettings::*field) {
  SolverSettingSpec s = spec(key, T::Number, unit, bounds, expected, meaning, since);
  s.group = G::Bond;
  s.bond_number = field;
  return s;
}
SolverSettingSpec number(const char* key, const char* unit, Interval bounds, const char* expected,
                         const char* meaning, std::uint32_t since, double SolverSettings::*field) {
  SolverSettingSpec s = spec(key, T::Number, unit, bounds, expected, meaning, since);
  s.number = field;
  return s;
}
SolverSettingSpec integer(const char* key, const char* unit, Interval bounds, const char* expected,
                          const char* meaning, std::uint32_t since, int SolverSettings::*field) {
  SolverSettingSpec s = spec(key, T::Integer, unit, bounds, expected, meaning, since);
  s.integer = field;
  return s;
}

std::vector<SolverSettingSpec> make_specs() {
  SolverSettingSpec method;
  method.key = "method";
  method.type = T::Method;
  method.unit = "-";
  method.expected = "one of";
  method.meaning =
      "how the contact impulses of a step are solved: nlgs (sweeps of the rigid law to tol / tol_max), "
      "nlgs_proximal (sweeps of the proximal law to tol / tol_max on its natural-map residual), newton "
      "(experimental: projected Newton with a sparse LDL^T, to velocity_tol), admm (ADMM with a sparse LDL^T, then "
      "proximal sweeps, to tol / tol_max on the natural-map residual); docs/solver.md";
  method.since = 9;
  return {
      number("dt", "s", stb::dt, "a time step", "time step", 4, &StepSettings::dt),
      number("tol", "dimensionless", sb::tol, "a tolerance",
             "nlgs: quadratic mean of a sweep's impulse changes / mean impulse; nlgs_proximal: rms natural-map "
             "residual",
             4, &SolverSettings::tol),
      number("tol_max", "dimensionless", sb::tol_max, "a tolerance", "the same, largest", 4,
             &SolverSettings::tol_max),
      integer("max_iter", "sweeps", sb::max_iter, "a number of sweeps",
              "sweeps per step at most (reaching it is reported)", 4, &SolverSettings::max_iter),
      integer("check_every", "sweeps", sb::check_every, "a number of sweeps",
              "sweeps between two convergence checks", 4, &SolverSettings::check_every),
      number("relax", "dimensionless", sb::relax, "an over-relaxation factor",
             "NLGS over-relaxation factor; 1: plain Gauss-Seidel", 4, &SolverSettings::relax),
      number("verlet_margin", "dimensionless", stb::verlet_margin, "a margin / smallest diameter",
             "neighbour-list margin / smallest diameter", 4, &StepSettings::verlet_margin),
      number("creep_correction", "dimensionless", bb::creep_correction, "a fraction",
             "fraction of a sticking bond's creep (gap, slip, rotation drift) steered back per step (construction "
             "stages use 0)",
             4, &BondSettings::creep_correction),
      number("extrapolate", "sweeps", sb::extrapolate, "the largest move along an NLGS drift in sweeps (0: off)",
             "largest move along a steady NLGS drift, in sweeps of the drift; 0: plain NLGS (docs/solver.md)", 5,
             &SolverSettings::extrapolate),
      integer("threads", "threads", sb::threads, "a number of NLGS threads",
              "NLGS threads; n >= 2 sweeps n slabs of the sample side by side (another Gauss-Seidel order: "
              "results depend on n, not on the machine; docs/solver.md)",
              6, &SolverSettings::threads),
      number("warm_start", "dimensionless", sb::warm_start, "a fraction of the last step's impulses",
             "fraction of the last step's impulses the iteration starts from; 1: full warm start (docs/solver.md)", 8,
             &SolverSettings::warm_start),
      method,
      number("velocity_tol", "dimensionless", sb::velocity_tol, "a relative velocity error",
             "newton: stop once the estimated velocity error (M-norm of the last step / of the velocities) is below "
             "this",
             9, &SolverSettings::velocity_tol),
      number("proximal_stiffness", "dimensionless", sb::proximal_stiffness, "a contact stiffness ratio",
             "newton, nlgs_proximal, admm: the proximal problem's contact stiffness, x 1 / (W_jj dt^2): a contact takes "
             "its impulse change over a step as a spring; larger is closer to rigid (docs/solver.md)",
             9, &SolverSettings::proximal_stiffness),
      integer("newton_sweeps", "sweeps", sb::newton_sweeps, "a number of sweeps",
              "newton: proximal sweeps before the first Newton step", 9, &SolverSettings::newton_sweeps),
      integer("newton_max_solves", "solves", sb::newton_max_solves, "a number of solves",
              "newton: linear solves per step at most", 9, &SolverSettings::newton_max_solves),
      number("admm_penalty", "dimensionless", sb::admm_penalty, "a penalty ratio",
             "admm: the starting penalty of a contact's row, x W_jj / sqrt(proximal_stiffness), W_jj its Delassus "
             "diagonal (docs/solver.md)", 11,
             &SolverSettings::admm_penalty),
      number("admm_relaxation", "dimensionless", sb::admm_relaxation, "a relaxation factor",
             "admm: over-relaxation of the z-step; 1: none", 11, &SolverSettings::admm_relaxation),
      integer("admm_adapt_every", "iterations", sb::admm_adapt_every, "a number of iterations",
              "admm: iterations between two adaptations of the penalty (residual balancing); 0: fixed", 11,
              &SolverSettings::admm_adapt_every),
      integer("admm_iterations", "iterations", sb::admm_iterations, "a number of iterations",
              "admm: ADMM iterations at most (fewer if tol / tol_max are met); proximal sweeps polish after "
              "them, to tol / tol_max or max_iter in all",
              11, &SolverSettings::admm_iterations),
  };
}

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

[[noreturn]] void bad(const SolverSettingSpec& spec, const std::string& got) {
  std::string what = "got " + got + ", expected ";
  if (spec.type == T::Method) {
    std::string names;
    for (const std::string& n : solver_method_names()) names += (names.empty() ? "" : ", ") + n;
    what += "one of " + names;
  } else {
    what += std::string(spec.expected) + " " + spec.bounds.text();
    if (std::string(spec.unit) == "s") what += " s";
  }
  throw InputError(std::string("solver.") + spec.key, what);
}

bool valid_method(SolverMethod m) {
  return m == SolverMethod::Nlgs || m == SolverMethod::ProximalNlgs || m == SolverMethod::Newton ||
         m == SolverMethod::Admm;
}

}  // namespace

const char* setting_group_name(SettingGroup g) {
  switch (g) {
    case G::Step: return "step";
    case G::Bond: return "bond";
    case G::Solver: return "solver";
  }
  return "?";
}

double& setting_number(Settings& s, const SolverSettingSpec& spec) {
  switch (spec.group) {
    case G::Step: return s.step.*spec.step_number;
    case G::Bond: return s.bond.*spec.bond_number;
    case G::Solver: break;
  }
  return s.solver.*spec.number;
}
double setting_number(const Settings& s, const SolverSettingSpec& spec) {
  return setting_number(const_cast<Settings&>(s), spec);  // only read
}
int& setting_integer(Settings& s, const SolverSettingSpec& spec) { return s.solver.*spec.integer; }

const std::vector<SolverSettingSpec>& solver_setting_specs() {
  static const std::vector<SolverSettingSpec> specs = make_specs();
  return specs;
}

const SolverSettingSpec* find_solver_setting(std::string_view key) {
  for (const SolverSettingSpec& s : solver_setting_specs())
    if (key == s.key) return &s;
  return nullptr;
}

std::vector<std::string> solver_method_names() {
  return {method_name(SolverMethod::Nlgs), method_name(SolverMethod::Newton), method_name(SolverMethod::ProximalNlgs),
          method_name(SolverMethod::Admm)};
}

void check_solver_settings(const Settings& s) {
  for (const SolverSettingSpec& spec : solver_setting_specs()) {
    switch (spec.type) {
      case T::Number: {
        const double v = setting_number(s, spec);
        // Integers pass the same Interval test as a double (exact for |n| < 2^53).
        if (!(std::isfinite(v) && spec.bounds.contains(v))) bad(spec, num(v));
        break;
      }
      case T::Integer: {
        const int v = s.solver.*spec.integer;
        if (!spec.bounds.contains(v)) bad(spec, std::to_string(v));
        break;
      }
      case T::Method:
        if (!valid_method(s.solver.method)) bad(spec, std::to_string(static_cast<int>(s.solver.method)));
        break;
    }
  }
}

void set_solver_setting(Settings& s, std::string_view key, std::string_view text) {
  const SolverSettingSpec* spec = find_solver_setting(key);
  if (spec == nullptr) throw InputError("solver." + std::string(key), "unknown solver setting");
  const std::string t(text);
  switch (spec->type) {
    case T::Number: {
      char* end = nullptr;
      const double v = std::strtod(t.c_str(), &end);
      if (t.empty() || end != t.c_str() + t.size()) bad(*spec, "'" + t + "'");
      setting_number(s, *spec) = v;
      return;
    }
    case T::Integer: {
      int v = 0;
      const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || ptr != t.data() + t.size()) bad(*spec, "'" + t + "'");
      setting_integer(s, *spec) = v;
      return;
    }
    case T::Method:
      for (SolverMethod m : {SolverMethod::Nlgs, SolverMethod::Newton, SolverMethod::ProximalNlgs, SolverMethod::Admm})
        if (t == method_name(m)) {
          s.solver.method = m;
          return;
        }
      bad(*spec, "'" + t + "'");
  }
}

void set_solver_settings(Settings& s, std::string_view text) {
  std::size_t k = 0;
  while (k < text.size()) {
    while (k < text.size() && (text[k] == ' ' || text[k] == ',' || text[k] == '\t' || text[k] == '\n')) ++k;
    const std::size_t b = k;
    while (k < text.size() && text[k] != ' ' && text[k] != ',' && text[k] != '\t' && text[k] != '\n') ++k;
    if (b == k) break;
    const std::string_view item = text.substr(b, k - b);
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos)
      throw InputError("solver", "got '" + std::string(item) + "', expected key=value");
    set_solver_setting(s, item.substr(0, eq), item.substr(eq + 1));
  }
}

std::string solver_setting_text(const Settings& s, const SolverSettingSpec& spec) {
  switch (spec.type) {
    case T::Number: {
      char buf[32];
      const auto r = std::to_chars(buf, buf + sizeof buf, setting_number(s, spec));
      return std::string(buf, r.ptr);
    }
    case T::Integer: return std::to_string(s.solver.*spec.integer);
    case T::Method: return method_name(s.solver.method);
  }
  return "";
}

bool solver_setting_is_default(const Settings& s, const SolverSettingSpec& spec) {
  const Settings d{};
  switch (spec.type) {
    case T::Number: return setting_number(s, spec) == setting_number(d, spec);
    case T::Integer: return s.solver.*spec.integer == d.solver.*spec.integer;
    case T::Method: return s.solver.method == d.solver.method;
  }
  return true;
}

}  // namespace cemcd
