// The steps of parse_case (case_file.hpp) on a TOML table, for a caller that
// builds or edits the table itself (the Python module, python/src/): the same
// registry, the same checks and the same messages as a case file. `origin`
// maps a key path to where its value came from ("--set solver.dt=1e-5").
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "case_file.hpp"

namespace cemcd::cli {

// The text of a case file; a folder or an unreadable file throws InputError
// naming the file (as load_case does).
std::string read_case_text(const std::filesystem::path& file);

// The TOML text as a table; a syntax error throws InputError "FILE:LINE:COLUMN".
toml::table parse_toml(std::string_view toml_text, const std::string& source_name);

// Every table and key of `root` against the registry (names, types, ranges,
// a stage's keys against its kind, required keys), without the checks on the
// case as a whole (a sample or disks, at least one stage): what a half-built
// case can already be refused for. Throws InputError.
void check_keys(const toml::table& root, const std::string& source_name,
                const std::map<std::string, std::string>& origin = {});

// The whole check of parse_case on a table: the case, its resolved text and hashes.
LoadedCase check_case(const toml::table& root, const std::string& source_name,
                      const std::map<std::string, std::string>& origin = {});

}  // namespace cemcd::cli
