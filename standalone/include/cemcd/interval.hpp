// The admissible values of a setting: an interval with open or closed ends,
// and the words an error message quotes ("in [0, 1]", "> 0"). A bound is
// written once (solver_bounds, law_bounds, kinetics_bounds, world_bounds in
// types.hpp) and read by both the core's input checks (world.cpp) and the
// case-file parser (cli/keys), so the two cannot drift apart.
#pragma once

#include <optional>
#include <string>

namespace cemcd {

struct Interval {
  std::optional<double> min;   // none: no lower bound
  bool min_exclusive = false;  // true: value > min; false: value >= min
  std::optional<double> max;   // none: no upper bound
  bool max_exclusive = false;  // true: value < max; false: value <= max

  // NaN is outside any bounded interval (every comparison with it is false).
  constexpr bool contains(double v) const {
    return (!min || (min_exclusive ? v > *min : v >= *min)) && (!max || (max_exclusive ? v < *max : v <= *max));
  }
  // "> 0", ">= 1", "<= 3", "in [0, 1]", "in (0, 2)"; "" for any value.
  std::string text() const;
};

constexpr Interval any_value() { return {}; }
constexpr Interval positive() { return {0.0, true, std::nullopt, false}; }
constexpr Interval non_negative() { return {0.0, false, std::nullopt, false}; }
constexpr Interval at_least(double v) { return {v, false, std::nullopt, false}; }
constexpr Interval fraction() { return {0.0, false, 1.0, false}; }                    // [0, 1]
constexpr Interval between(double lo, double hi) { return {lo, false, hi, false}; }  // [lo, hi]
constexpr Interval open_between(double lo, double hi) { return {lo, true, hi, true}; }  // (lo, hi)

}  // namespace cemcd
