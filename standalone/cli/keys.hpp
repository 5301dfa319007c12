// The one registry of case-file keys: for every table and key its type, unit,
// default, allowed range and meaning, and how it is stored into a CaseDef.
// The strict parser (case_file.cpp) accepts exactly these keys and the help
// text (`cemcd --help`, `cemcd run --help`) is printed from them.
//
// To add a table or a key, e.g. the protocol's:
//  - a key: one KeySpec in make_keys() (keys.cpp) and the CaseDef field it sets
//    (case_def.hpp); its default text read from a default-constructed struct;
//  - a table: one TableSpec in make_tables() and its keys; a law table
//    ([construction], [initial], [residual]) reuses add_law_keys() with its
//    own LawSelector;
//  - a stage kind: one StageKindSpec in make_stage_kinds(), its keys with
//    stage_kinds = {"kind", ...} (a key of another kind is refused, naming
//    it), and its runner (stages.hpp, run_case.cpp).
// Nothing in the parser or the help changes. Checks on the case as a whole
// ([sample] or [[disk]], protocol stages needing a box) are in
// case_file.cpp (check_whole).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "case_def.hpp"
#include "cemcd/types.hpp"

namespace cemcd::cli {

enum class ValueType {
  Number,   // TOML float or integer; must be finite
  Integer,  // TOML integer
  Boolean,
  String,   // one of KeySpec::choices when these are given
  Vector2,  // [x, y] of two numbers
};

// A value after type checking (Number: double; Integer: int64; Vector2: Vec2).
using KeyValue = std::variant<double, std::int64_t, bool, std::string, Vec2>;

// Bounds of a Number or Integer key, checked by the parser so that the error
// names the key and where its value came from (file or --set). The solver
// keys take the core's own bounds (types.hpp solver_bounds), which the core
// checks again as the guard of a CaseDef made in code.
using Range = Interval;
using cemcd::any_value;
using cemcd::at_least;
using cemcd::between;
using cemcd::fraction;
using cemcd::non_negative;
using cemcd::open_between;
using cemcd::positive;

// Thrown by a KeySetter for a value its type and Range let through but the
// key still rejects; what() says what was expected ("an integer <= 2147483647").
// The parser turns it into an InputError naming the key and the value.
class ValueRejected : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Stores a checked value into a case. `index` is the element of an array
// table ([[disk]] number 3 -> 3); 0 for plain tables.
using KeySetter = std::function<void(CaseDef&, std::size_t index, const KeyValue&)>;

struct KeySpec {
  std::string table;         // "world", "disk", ...
  std::string key;           // "gravity", "r", ...
  ValueType type = ValueType::Number;
  std::string unit;          // "m", "kg/m^3", "dimensionless", "-" for strings/booleans
  std::string default_text;  // printed default; "required" or "none" when there is none
  bool required = false;     // must be given (in each element of an array table)
  Range range;               // Number / Integer only
  std::vector<std::string> choices;      // String only: allowed values (empty: any)
  std::vector<std::string> stage_kinds;  // table "stage" only: kinds that use the key (empty: all)
  std::string meaning;       // one line
  KeySetter set;
};

struct TableSpec {
  std::string name;     // "world"; written [world], or [[disk]] when is_array
  bool is_array = false;
  std::string meaning;  // one line
};

// A kind of [[stage]] (the value of stage.kind).
struct StageKindSpec {
  std::string name;     // "steps"
  std::string meaning;  // one line
};

class KeyRegistry {
 public:
  // The registry of this program (built once).
  static const KeyRegistry& get();

  const std::vector<TableSpec>& tables() const { return tables_; }
  const std::vector<KeySpec>& keys() const { return keys_; }
  const std::vector<StageKindSpec>& stage_kinds() const { return stage_kinds_; }

  const TableSpec* find_table(std::string_view name) const;
  const KeySpec* find_key(std::string_view table, std::string_view key) const;
  const StageKindSpec* find_stage_kind(std::string_view name) const;
  std::vector<const KeySpec*> keys_of(std::string_view table) const;
  // Keys of table "stage" that a stage of this kind accepts ("kind" included).
  std::vector<const KeySpec*> stage_keys_of(std::string_view kind) const;

  // The key table for --help: every table, key, type, unit, default, meaning.
  std::string help_text() const;

  KeyRegistry(std::vector<TableSpec> tables, std::vector<KeySpec> keys,
              std::vector<StageKindSpec> stage_kinds);

 private:
  std::vector<TableSpec> tables_;
  std::vector<KeySpec> keys_;
  std::vector<StageKindSpec> stage_kinds_;
};

// "number", "integer", "boolean", "string", "[x, y] of numbers".
std::string type_name(ValueType type);
// Comma-separated names, e.g. for "expected one of: a, b, c".
std::string join(const std::vector<std::string>& names, std::string_view separator = ", ");

}  // namespace cemcd::cli
