#include "py_values.hpp"

#include <fmt/format.h>

#include "cemcd/types.hpp"

namespace cemcd::py {
namespace pb = pybind11;

std::string toml_text(const std::string& key, const pb::handle& value) {
  if (pb::isinstance<pb::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  // numpy's bool is not a Python bool
  if (pb::hasattr(value, "dtype") && pb::str(value.attr("dtype").attr("kind")).cast<std::string>() == "b")
    return PyObject_IsTrue(value.ptr()) == 1 ? "true" : "false";
  if (pb::isinstance<pb::str>(value)) return pb::module_::import("json").attr("dumps")(value).cast<std::string>();
  if (PyIndex_Check(value.ptr())) return pb::str(pb::int_(pb::reinterpret_borrow<pb::object>(value))).cast<std::string>();
  if (PyFloat_Check(value.ptr()) || pb::hasattr(value, "__float__")) {
    const std::string r = pb::repr(pb::float_(pb::reinterpret_borrow<pb::object>(value))).cast<std::string>();
    return r;  // "inf" and "nan" are TOML too (and then refused: keys want finite numbers)
  }
  if (pb::isinstance<pb::sequence>(value)) {
    std::string out = "[";
    bool first = true;
    for (const pb::handle item : value) {
      if (!first) out += ", ";
      out += toml_text(key, item);
      first = false;
    }
    return out + "]";
  }
  throw InputError(key, fmt::format("cannot be set to {} (a {}); expected a number, integer, boolean, string or "
                                    "[x, y]",
                                    pb::repr(value).cast<std::string>(),
                                    pb::str(value.get_type().attr("__name__")).cast<std::string>()));
}

pb::object to_python(const toml::node& node) {
  if (const auto* v = node.as_boolean()) return pb::bool_(v->get());
  if (const auto* v = node.as_integer()) return pb::int_(v->get());
  if (const auto* v = node.as_floating_point()) return pb::float_(v->get());
  if (const auto* v = node.as_string()) return pb::str(v->get());
  if (const auto* a = node.as_array()) {
    pb::list out;
    for (const toml::node& item : *a) out.append(to_python(item));
    return std::move(out);
  }
  if (const auto* t = node.as_table()) {
    pb::dict out;
    for (auto&& [k, item] : *t) out[pb::str(std::string(k.str()))] = to_python(item);
    return std::move(out);
  }
  return pb::none();
}

}  // namespace cemcd::py
