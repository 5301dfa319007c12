// The registry of [solver] settings (cemcd/solver_settings.hpp) after the
// split into groups: each entry writes the field of the group it names and
// nothing else, and the keys users write are still in [solver].
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>

#include "cemcd/solver_settings.hpp"

namespace cemcd::test {
namespace {

TEST(SettingsRegistry, EachEntryWritesOnlyItsGroup) {
  const std::map<std::string, std::string> groups_by_hand = {
      {"dt", "step"}, {"verlet_margin", "step"}, {"creep_correction", "bond"}};
  for (const SolverSettingSpec& spec : solver_setting_specs()) {
    const auto it = groups_by_hand.find(spec.key);
    EXPECT_EQ(setting_group_name(spec.group), it == groups_by_hand.end() ? "solver" : it->second) << spec.key;
    if (spec.type != SolverSettingSpec::Type::Number) continue;
    Settings s;
    setting_number(s, spec) = 0.123;
    const Settings d;
    // Only the named group differs from the defaults.
    EXPECT_EQ(std::memcmp(&s.step, &d.step, sizeof s.step) != 0, spec.group == SettingGroup::Step) << spec.key;
    EXPECT_EQ(s.bond.creep_correction != d.bond.creep_correction, spec.group == SettingGroup::Bond) << spec.key;
    EXPECT_EQ(solver_setting_text(s, spec), "0.123") << spec.key;
  }
}

TEST(SettingsRegistry, TextSetsEveryGroupByItsSolverKey) {
  Settings s;
  set_solver_settings(s, "dt=2e-5 verlet_margin=0.3 creep_correction=0.5 tol=1e-7 method=newton");
  EXPECT_EQ(s.step.dt, 2e-5);
  EXPECT_EQ(s.step.verlet_margin, 0.3);
  EXPECT_EQ(s.bond.creep_correction, 0.5);
  EXPECT_EQ(s.solver.tol, 1e-7);
  EXPECT_EQ(s.solver.method, SolverMethod::Newton);
  s.bond.creep_correction = 1.5;
  try {
    check_solver_settings(s);
    FAIL() << "accepted creep_correction = 1.5";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "solver.creep_correction");
  }
}

}  // namespace
}  // namespace cemcd::test
