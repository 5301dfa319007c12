// A summary.json quantity: {"value": v, "unit": "..."}; an empty optional is
// written as null (a quantity the run does not define).
#pragma once

#include <optional>

#include <nlohmann/json.hpp>

namespace cemcd::cli {

template <class T>
nlohmann::ordered_json quantity(const T& value, const char* unit) {
  return nlohmann::ordered_json{{"value", value}, {"unit", unit}};
}
inline nlohmann::ordered_json quantity(const std::optional<double>& value, const char* unit) {
  return nlohmann::ordered_json{{"value", value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr)},
                                {"unit", unit}};
}

}  // namespace cemcd::cli
