// The [solver] table's settings described once: key, group, type, unit,
// bounds, what a value is, meaning, and the checkpoint format that first
// holds it. The case file's [solver] keys and --help (cli/keys.cpp), the
// core's check (world.cpp), the state codec (state_codec.cpp) and the YADE
// engine's `solverSettings` attribute all read this table: adding a setting
// is a field of its group's struct (types.hpp: StepSettings, BondSettings,
// SolverSettings), one entry here and the code that uses it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cemcd/types.hpp"

namespace cemcd {

// Which struct of Settings a setting lives in (its key stays in [solver]).
enum class SettingGroup : std::uint8_t { Step, Bond, Solver };
const char* setting_group_name(SettingGroup g);  // "step", "bond", "solver"

struct SolverSettingSpec {
  enum class Type : std::uint8_t { Number, Integer, Method };
  const char* key = "";       // the [solver] key
  SettingGroup group = SettingGroup::Solver;
  Type type = Type::Number;
  const char* unit = "";      // as --help prints it: "s", "sweeps", "dimensionless", "-"
  Interval bounds{};          // Number, Integer
  const char* expected = "";  // what a value is, before its bounds in an error ("a time step")
  const char* meaning = "";   // one line, for --help
  std::uint32_t since = 4;    // the checkpoint format that first holds it (older formats: the default)
  // Where the value is: one of these, by group and type (setting_number / setting_integer).
  double StepSettings::*step_number = nullptr;
  double BondSettings::*bond_number = nullptr;
  double SolverSettings::*number = nullptr;
  int SolverSettings::*integer = nullptr;
};

// Every setting, in the checkpoint's order.
const std::vector<SolverSettingSpec>& solver_setting_specs();
const SolverSettingSpec* find_solver_setting(std::string_view key);

// The names solver.method takes, in SolverMethod order.
std::vector<std::string> solver_method_names();

// The field of a Number setting (any group) or of an Integer one.
double& setting_number(Settings& s, const SolverSettingSpec& spec);
double setting_number(const Settings& s, const SolverSettingSpec& spec);
int& setting_integer(Settings& s, const SolverSettingSpec& spec);

// Each setting within its bounds, or an InputError naming solver.KEY, the
// value and what was expected.
void check_solver_settings(const Settings& s);

// One setting from its text (a number, an integer, a method's name); an
// InputError naming solver.KEY for an unknown key or a value that is not
// one. The bounds are check_solver_settings'.
void set_solver_setting(Settings& s, std::string_view key, std::string_view text);
// "key=value key=value ..." (spaces or commas between), for front ends that
// pass settings as one text (the YADE engine).
void set_solver_settings(Settings& s, std::string_view text);

// The setting's value as text (--help's default; the shortest exact form).
std::string solver_setting_text(const Settings& s, const SolverSettingSpec& spec);
// Whether the setting has Settings{}'s value.
bool solver_setting_is_default(const Settings& s, const SolverSettingSpec& spec);

}  // namespace cemcd
