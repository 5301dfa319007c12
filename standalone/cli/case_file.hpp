// Strict reading of a case file (TOML) into a CaseDef, with --set overrides.
// Every table and key must be in the key registry (keys.hpp); a wrong type,
// an out-of-range value, a missing required key, a TOML syntax error or a bad
// override throws cemcd::InputError naming the key path ("solver.dt",
// "disk[3].r", "stage[0].steps") or, for syntax errors, "FILE:LINE:COLUMN".
// Physical checks on the whole world (overlaps, disks outside the walls) are
// the core's: cemcd::World's constructor throws them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "case_def.hpp"

namespace cemcd::cli {

struct LoadedCase {
  CaseDef def;
  std::string resolved_toml;  // the case with the overrides applied, as TOML (for the record)
  // What a checkpoint of this case carries and --resume checks: the hash of
  // resolved_toml with sample.from's path replaced by the hash of the
  // checkpoint it names, so that another spelling of the same folder
  // ("../runs/x", "/abs/runs/x") is the same case.
  std::uint64_t case_hash = 0;
  // The hash of resolved_toml as written, path spelling included: what
  // checkpoints of sample.from cases held until December 2026; still accepted.
  std::uint64_t case_hash_as_spelled = 0;
  // sample.from's checkpoint carried its CRC-64 and it matched (false: a file
  // written before checkpoints carried one; its state was checked all the same).
  bool start_verified = true;
};

// Reads and checks `file`; `overrides` are "table.key=value" or
// "table.INDEX.key=value" (arrays of tables), applied in order before checking.
// The value is TOML ("0.3", "[0, -9.81]", "\"never\""); a bare word that is
// not TOML is taken as a string for string keys ("bond=never").
LoadedCase load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// Same, from TOML text; `source_name` names it in messages.
LoadedCase parse_case(std::string_view toml_text, const std::string& source_name,
                      const std::vector<std::string>& overrides = {});

}  // namespace cemcd::cli
