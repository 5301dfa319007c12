#include "py_case.hpp"

#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "case_table.hpp"
#include "cemcd/types.hpp"
#include "overrides.hpp"

namespace cemcd::py {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

}  // namespace

CaseBuilder::CaseBuilder(std::string source_name) : source_(std::move(source_name)) {}

CaseBuilder CaseBuilder::from_text(const std::string& text, const std::string& source_name,
                                   const std::vector<std::string>& overrides) {
  CaseBuilder c(source_name);
  toml::table root = cli::parse_toml(text, source_name);
  std::map<std::string, std::string> origin;
  for (const std::string& o : overrides) cli::apply_override(root, o, origin);
  c.commit(std::move(root), std::move(origin));
  return c;
}

CaseBuilder CaseBuilder::from_file(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return from_text(cli::read_case_text(file), file.string(), overrides);
}

void CaseBuilder::commit(toml::table candidate, std::map<std::string, std::string> origin) {
  cli::check_keys(candidate, source_, origin);  // throws InputError; then nothing changes
  root_ = std::move(candidate);
  origin_ = std::move(origin);
}

void CaseBuilder::set(const std::string& override_text) {
  toml::table candidate = root_;
  std::map<std::string, std::string> origin = origin_;
  cli::apply_override(candidate, override_text, origin);
  commit(std::move(candidate), std::move(origin));
}

std::size_t CaseBuilder::add_stage(const std::string& kind, const std::vector<std::string>& keys) {
  toml::table candidate = root_;
  if (!candidate.contains("stage")) candidate.insert("stage", toml::array{});
  toml::array* stages = candidate["stage"].as_array();
  if (!stages) throw InputError("stage", "expected [[stage]] tables");
  toml::table stage;
  stage.insert("kind", kind);
  stages->push_back(std::move(stage));
  const std::size_t index = stages->size() - 1;
  std::map<std::string, std::string> origin = origin_;
  origin[fmt::format("stage[{}].kind", index)] = fmt::format("add_stage(\"{}\")", kind);
  for (const std::string& key_value : keys)
    cli::apply_override(candidate, fmt::format("stage.{}.{}", index, key_value), origin);
  commit(std::move(candidate), std::move(origin));
  return index;
}

void CaseBuilder::set_disks(const DiskColumns& d) {
  const std::size_t n = d.x.size();
  const auto check = [&](const std::vector<double>& column, const char* name) {
    if (!column.empty() && column.size() != n)
      throw InputError(std::string("disk.") + name,
                       fmt::format("{} values for {} disks (x has {}); give one per disk", column.size(), n, n));
  };
  check(d.y, "y");
  check(d.r, "r");
  if (d.y.size() != n || d.r.size() != n)
    throw InputError("disk", fmt::format("x, y and r are required, one per disk (got {}, {}, {})", n, d.y.size(),
                                         d.r.size()));
  for (const auto& [column, name] : {std::pair{&d.theta, "theta"}, {&d.vx, "vx"}, {&d.vy, "vy"}, {&d.w, "w"},
                                     {&d.fx, "fx"}, {&d.fy, "fy"}, {&d.torque, "torque"}})
    check(*column, name);
  if (!d.fixed.empty() && d.fixed.size() != n)
    throw InputError("disk.fixed", fmt::format("{} values for {} disks; give one per disk", d.fixed.size(), n));
  toml::array disks;
  for (std::size_t i = 0; i < n; ++i) {
    toml::table t;
    t.insert("x", d.x[i]);
    t.insert("y", d.y[i]);
    t.insert("r", d.r[i]);
    for (const auto& [column, name] : {std::pair{&d.theta, "theta"}, {&d.vx, "vx"}, {&d.vy, "vy"}, {&d.w, "w"},
                                       {&d.fx, "fx"}, {&d.fy, "fy"}, {&d.torque, "torque"}})
      if (!column->empty()) t.insert(name, (*column)[i]);
    if (!d.fixed.empty()) t.insert("fixed", static_cast<bool>(d.fixed[i]));
    disks.push_back(std::move(t));
  }
  toml::table candidate = root_;
  if (n == 0)
    candidate.erase("disk");
  else
    candidate.insert_or_assign("disk", std::move(disks));
  std::map<std::string, std::string> origin;
  for (const auto& [path, where] : origin_)
    if (path.rfind("disk[", 0) != 0) origin.emplace(path, where);  // the disks' old origins are gone
  commit(std::move(candidate), std::move(origin));
}

void CaseBuilder::remove(const std::string& path) {
  const std::vector<std::string> parts = split_path(path);
  toml::table candidate = root_;
  bool removed = false;
  if (parts.size() == 1) {
    removed = candidate.erase(parts[0]) > 0;
  } else if (toml::array* elements = candidate[parts[0]].as_array()) {
    std::size_t index = 0;
    const bool numbered = !parts[1].empty() && parts[1].size() <= 9 && parts[1].find_first_not_of("0123456789") == std::string::npos;
    if (numbered) index = std::stoul(parts[1]);
    if (numbered && index < elements->size()) {
      if (parts.size() == 2) {
        elements->erase(elements->begin() + static_cast<std::ptrdiff_t>(index));
        removed = true;
      } else if (parts.size() == 3) {
        if (toml::table* t = (*elements)[index].as_table()) removed = t->erase(parts[2]) > 0;
      }
    }
  } else if (parts.size() == 2) {
    if (toml::table* t = candidate[parts[0]].as_table()) removed = t->erase(parts[1]) > 0;
  }
  if (!removed) throw InputError(path, "not in the case: nothing to remove");
  std::map<std::string, std::string> origin = origin_;
  // Elements after a removed one move down: their recorded origins would name the wrong element.
  if (parts.size() == 2 && candidate[parts[0]].is_array())
    for (auto it = origin.begin(); it != origin.end();)
      it = it->first.rfind(parts[0] + "[", 0) == 0 ? origin.erase(it) : std::next(it);
  commit(std::move(candidate), std::move(origin));
}

std::string CaseBuilder::text() const {
  std::ostringstream out;
  out << toml::toml_formatter(root_) << '\n';
  return out.str();
}

cli::LoadedCase CaseBuilder::check() const { return cli::check_case(root_, source_, origin_); }

}  // namespace cemcd::py
