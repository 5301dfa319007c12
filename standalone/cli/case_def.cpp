#include "case_def.hpp"

#include <stdexcept>

namespace cemcd::cli {

bool is_protocol_kind(const std::string& kind) {
  return kind == "aggregate" || kind == "densify" || kind == "confine" || kind == "shear";
}

StageKind protocol_kind(const std::string& kind) {
  if (kind == "aggregate") return StageKind::Aggregate;
  if (kind == "densify") return StageKind::Densify;
  if (kind == "confine") return StageKind::Confine;
  if (kind == "shear") return StageKind::Shear;
  throw std::logic_error("not a protocol stage kind: " + kind);
}

}  // namespace cemcd::cli
