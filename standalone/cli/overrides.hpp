// --set overrides: "table.key=value" or "table.INDEX.key=value" written into a
// parsed case (a TOML table) before the strict check, so overridden values go
// through exactly the same checks as values from the file.
#pragma once

#include <map>
#include <string>

#include <toml++/toml.h>

namespace cemcd::cli {

// Applies one override to `root`. Throws InputError (key: the key path, e.g.
// "solver.dt", "disk[3].r"; or "--set" for a malformed override) when it names
// an unknown table or key, an element that the case does not have, or a value
// that is not TOML for a non-string key. Records in `origin` the key path ->
// "--set TEXT", so later messages can say where a value came from.
void apply_override(toml::table& root, const std::string& text,
                    std::map<std::string, std::string>& origin);

}  // namespace cemcd::cli
