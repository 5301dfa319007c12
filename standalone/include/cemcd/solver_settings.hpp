// The solver's settings described once: key, type, unit, bounds, what a
// value is, meaning, and the checkpoint format that first holds it. The
// case file's [solver] keys and --help (cli/keys.cpp), the core's check
// (world.cpp), the checkpoint's fields (cli/checkpoint.cpp) and the YADE
// engine's `solver` attribute all read this table: adding a setting is a
// field of SolverSettings (types.hpp), one entry here and the code that
// uses it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cemcd/types.hpp"

namespace cemcd {

struct SolverSettingSpec {
  enum class Type : std::uint8_t { Number, Integer, Method };
  const char* key = "";       // the [solver] key
  Type type = Type::Number;
  const char* unit = "";      // as --help prints it: "s", "sweeps", "dimensionless", "-"
  Interval bounds{};          // Number, Integer
  const char* expected = "";  // what a value is, before its bounds in an error ("a time step")
  const char* meaning = "";   // one line, for --help
  std::uint32_t since = 4;    // the checkpoint format that first holds it (older formats: the default)
  double SolverSettings::*number = nullptr;
  int SolverSettings::*integer = nullptr;
};

// Every setting, in the checkpoint's order.
const std::vector<SolverSettingSpec>& solver_setting_specs();
const SolverSettingSpec* find_solver_setting(std::string_view key);

// The names solver.method takes, in SolverMethod order.
std::vector<std::string> solver_method_names();

// Each setting within its bounds, or an InputError naming solver.KEY, the
// value and what was expected.
void check_solver_settings(const SolverSettings& s);

// One setting from its text (a number, an integer, a method's name); an
// InputError naming solver.KEY for an unknown key or a value that is not
// one. The bounds are check_solver_settings'.
void set_solver_setting(SolverSettings& s, std::string_view key, std::string_view text);
// "key=value key=value ..." (spaces or commas between), for front ends that
// pass settings as one text (the YADE engine).
void set_solver_settings(SolverSettings& s, std::string_view text);

// The setting's value as text (--help's default; the shortest exact form).
std::string solver_setting_text(const SolverSettings& s, const SolverSettingSpec& spec);
// Whether the setting differs from SolverSettings{}'s.
bool solver_setting_is_default(const SolverSettings& s, const SolverSettingSpec& spec);

}  // namespace cemcd
