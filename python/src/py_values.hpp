// Python values <-> TOML: a Python value as the TOML text of a `--set`
// override (so a key set from Python goes through exactly the case file's
// checks), and a TOML node of a case as a Python value.
#pragma once

#include <string>

#include <pybind11/pybind11.h>
#include <toml++/toml.h>

namespace cemcd::py {

// bool -> true/false, int -> 3, float -> repr (17 significant digits at most,
// reads back to the same double), str -> a TOML string, a sequence -> [a, b].
// Throws InputError(key, ...) for a value no key can take (None, a dict).
std::string toml_text(const std::string& key, const pybind11::handle& value);

// A TOML node as bool, int, float, str, list or dict.
pybind11::object to_python(const toml::node& node);

}  // namespace cemcd::py
