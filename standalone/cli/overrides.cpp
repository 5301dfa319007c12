#include "overrides.hpp"

#include <cstdlib>
#include <vector>

#include <fmt/format.h>

#include "cemcd/types.hpp"
#include "keys.hpp"

namespace cemcd::cli {
namespace {

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto pos = s.find(sep, start);
    parts.push_back(s.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) return parts;
    start = pos + 1;
  }
}

std::vector<std::string> table_names(const KeyRegistry& reg) {
  std::vector<std::string> names;
  for (const auto& t : reg.tables()) names.push_back(t.name);
  return names;
}

std::vector<std::string> key_names(const KeyRegistry& reg, const std::string& table) {
  std::vector<std::string> names;
  for (const KeySpec* k : reg.keys_of(table)) names.push_back(k->key);
  return names;
}

bool parse_index(const std::string& s, std::size_t& index) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  index = static_cast<std::size_t>(std::strtoul(s.c_str(), nullptr, 10));
  return true;
}

// The override's value as a TOML node; a bare word for a string key is a string.
toml::table parse_value(const KeySpec& spec, const std::string& path, const std::string& value,
                        const std::string& text) {
  if (value.find_first_of("\r\n") == std::string::npos) {
    try {
      toml::table parsed = toml::parse("value = " + value, std::string_view("--set"));
      if (parsed.size() == 1 && parsed.contains("value")) return parsed;
    } catch (const toml::parse_error& e) {
      if (spec.type != ValueType::String)
        throw InputError(path, fmt::format("--set {}: '{}' is not a TOML value ({})", text, value,
                                           e.description()));
    }
  }
  if (spec.type == ValueType::String && value.find_first_of("\r\n") == std::string::npos) {
    toml::table bare;
    bare.insert("value", value);
    return bare;
  }
  throw InputError(path, fmt::format("--set {}: '{}' is not a single TOML value", text, value));
}

}  // namespace

void apply_override(toml::table& root, const std::string& text,
                    std::map<std::string, std::string>& origin) {
  const KeyRegistry& reg = KeyRegistry::get();
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("--set", fmt::format("expected table.key=value (e.g. solver.dt=1e-5), got '{}'", text));
  const std::string lhs = trim(text.substr(0, eq));
  const std::string value = trim(text.substr(eq + 1));
  const std::vector<std::string> parts = split(lhs, '.');
  if (parts.size() < 2 || parts.size() > 3 || parts.front().empty() || parts.back().empty())
    throw InputError("--set", fmt::format("expected table.key=value or table.INDEX.key=value, got '{}'", text));

  const std::string& table = parts.front();
  const std::string& key = parts.back();
  const TableSpec* tspec = reg.find_table(table);
  if (!tspec)
    throw InputError(lhs, fmt::format("--set {}: unknown table [{}]; expected one of: {}", text, table,
                                      join(table_names(reg))));
  if (tspec->is_array && parts.size() == 2)
    throw InputError(lhs, fmt::format("--set {}: [[{}]] is repeated; name the element, e.g. {}.0.{}=...",
                                      text, table, table, key));
  if (!tspec->is_array && parts.size() == 3)
    throw InputError(lhs, fmt::format("--set {}: [{}] is not repeated; write {}.{}=...", text, table,
                                      table, key));

  std::size_t index = 0;
  std::string path = table + "." + key;
  if (tspec->is_array) {
    if (!parse_index(parts[1], index))
      throw InputError(lhs, fmt::format("--set {}: '{}' is not an element number (0, 1, 2 ...)", text,
                                        parts[1]));
    path = fmt::format("{}[{}].{}", table, index, key);
  }
  const KeySpec* spec = reg.find_key(table, key);
  if (!spec)
    throw InputError(path, fmt::format("--set {}: unknown key; [{}] has: {}", text, table,
                                       join(key_names(reg, table))));

  toml::table parsed = parse_value(*spec, path, value, text);
  toml::node& new_value = *parsed.get("value");

  toml::table* target = nullptr;
  if (tspec->is_array) {
    toml::array* elements = root[table].as_array();
    const std::size_t count = elements ? elements->size() : 0;
    if (index >= count)
      throw InputError(fmt::format("{}[{}]", table, index),
                       fmt::format("--set {}: the case has {} [[{}]] (elements 0 to {})", text, count,
                                   table, count == 0 ? std::string("none") : std::to_string(count - 1)));
    target = (*elements)[index].as_table();
    if (!target)
      throw InputError(fmt::format("{}[{}]", table, index), "expected a table in the [[" + table + "]] array");
  } else {
    if (!root.contains(table)) root.insert(table, toml::table{});
    target = root[table].as_table();
    if (!target) throw InputError(table, fmt::format("expected a table [{}]", table));
  }
  new_value.visit([&](auto& node) { target->insert_or_assign(key, node); });
  origin[path] = "--set " + text;
}

}  // namespace cemcd::cli
