// A case built or edited from Python: a TOML table checked against the case
// file's key registry at every change (cli/case_table.hpp), so a wrong key,
// type or range is refused when it is set, with the message a case file or
// `cemcd run --set` gets; the case as a whole (a sample or disks, stages) is
// checked by check(), as `cemcd run` checks it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "case_file.hpp"

namespace cemcd::py {

// The columns of [[disk]] tables, one entry per disk (SI units: m, rad, m/s,
// rad/s, N/m, N). Empty optional columns are left out (the key's default).
struct DiskColumns {
  std::vector<double> x, y, r;                  // m
  std::vector<double> theta, vx, vy, w;         // rad, m/s, m/s, rad/s
  std::vector<double> fx, fy, torque;           // N/m, N/m, N
  std::vector<bool> fixed;
};

class CaseBuilder {
 public:
  // An empty case; `source_name` names it in messages, and a relative
  // sample.from is taken from its folder (as from a case file's).
  explicit CaseBuilder(std::string source_name = "<python>");
  // A case file (TOML) with `overrides` ("table.key=value", as --set).
  static CaseBuilder from_file(const std::filesystem::path& file, const std::vector<std::string>& overrides);
  static CaseBuilder from_text(const std::string& text, const std::string& source_name,
                               const std::vector<std::string>& overrides);

  // "table.key=value" or "table.INDEX.key=value" with a TOML value, exactly
  // as `cemcd run --set`; refused (InputError) unless the key takes it.
  void set(const std::string& override_text);
  // Appends a [[stage]] of this kind with its keys ("key=value", TOML
  // values; the required ones among them) and returns its index.
  std::size_t add_stage(const std::string& kind, const std::vector<std::string>& keys);
  // Replaces the [[disk]] tables by these columns (checked like a case file's).
  void set_disks(const DiskColumns& disks);
  // Removes a key ("solver.dt", "stage.1.gamma_max"), or a whole table ("world", "stage.1").
  void remove(const std::string& path);

  const toml::table& table() const { return root_; }
  const std::string& source_name() const { return source_; }
  std::string text() const;  // the case as TOML
  // The whole check (cli::check_case): the case `cemcd run` would run.
  cli::LoadedCase check() const;

 private:
  void commit(toml::table candidate, std::map<std::string, std::string> origin);

  toml::table root_;
  std::string source_;
  std::map<std::string, std::string> origin_;  // key path -> "--set ..." (for the messages)
};

}  // namespace cemcd::py
