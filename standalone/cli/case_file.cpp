#include "case_file.hpp"
#include "case_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "cemcd/sample.hpp"
#include "cemcd/types.hpp"
#include "cemcd/world.hpp"
#include "case_limits.hpp"
#include "checkpoint.hpp"
#include "keys.hpp"
#include "overrides.hpp"

namespace cemcd::cli {
namespace {

std::vector<std::string> names_of(const std::vector<const KeySpec*>& keys) {
  std::vector<std::string> names;
  for (const KeySpec* k : keys) names.push_back(k->key);
  return names;
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::vector<std::string> q;
  for (const auto& n : names) q.push_back("\"" + n + "\"");
  return join(q);
}

std::string table_header(const TableSpec& t) {
  return t.is_array ? "[[" + t.name + "]]" : "[" + t.name + "]";
}

// "the string \"abc\"", "the integer 3", ...: what a case gave.
std::string describe(const toml::node& n) {
  if (const auto* v = n.as_string()) return fmt::format("the string \"{}\"", v->get());
  if (const auto* v = n.as_integer()) return fmt::format("the integer {}", v->get());
  if (const auto* v = n.as_floating_point()) return fmt::format("the number {}", v->get());
  if (const auto* v = n.as_boolean()) return fmt::format("the boolean {}", v->get() ? "true" : "false");
  if (const auto* a = n.as_array()) return fmt::format("an array of {} element(s)", a->size());
  if (n.is_table()) return "a table";
  return "a date/time";
}

// What a key expects, e.g. "a number > 0 (s)", "one of \"touching\", \"never\"".
std::string expectation(const KeySpec& k) {
  std::string e;
  switch (k.type) {
    case ValueType::Number: e = "a number"; break;
    case ValueType::Integer: e = "an integer"; break;
    case ValueType::Boolean: e = "a boolean (true or false)"; break;
    case ValueType::String: e = k.choices.empty() ? "a string" : "one of " + quoted_list(k.choices); break;
    case ValueType::Vector2: e = "[x, y], an array of two numbers"; break;
  }
  if (const std::string r = k.range.text(); !r.empty()) e += " " + r;
  if (k.unit != "-" && !k.unit.empty()) e += " (" + k.unit + ")";
  return e;
}

class CaseReader {
 public:
  CaseReader(std::string source, const std::map<std::string, std::string>& origin)
      : reg_(KeyRegistry::get()), source_(std::move(source)), origin_(origin),
        base_dir_(std::filesystem::path(source_).parent_path()) {
    def_.source = source_;
  }

  bool start_verified() const { return start_verified_; }

  // whole_case false: only each table and key (check_keys), not the case as a whole.
  CaseDef read(const toml::table& root, bool whole_case = true) {
    for (auto&& [k, node] : root) {
      const std::string name(k.str());
      const TableSpec* t = reg_.find_table(name);
      if (!t) {
        if (node.is_table() || node.is_array_of_tables())
          throw InputError(name, fmt::format("unknown table [{}]{}; expected one of: {}", name, where(name, node),
                                             all_tables()));
        throw InputError(name, fmt::format("unknown top-level key{}; keys belong to a table: {}", where(name, node),
                                           all_tables()));
      }
      if (t->name == "sample" && !def_.sample) def_.sample.emplace();  // [sample] given, even empty
      if (t->is_array)
        read_array(*t, node);
      else if (const toml::table* tbl = node.as_table())
        read_table(*t, *tbl, name, 0);
      else
        throw InputError(name, fmt::format("expected a table [{}], got {}{}", name, describe(node), where(name, node)));
    }
    if (whole_case) check_whole(root);
    return std::move(def_);
  }

 private:
  std::string all_tables() const {
    std::vector<std::string> names;
    for (const auto& t : reg_.tables()) names.push_back(table_header(t));
    return join(names);
  }

  // " (at FILE:LINE)" or " (from --set ...)".
  std::string where(const std::string& path, const toml::node& node) const {
    if (auto it = origin_.find(path); it != origin_.end()) return " (from " + it->second + ")";
    const auto& src = node.source();
    if (src.begin.line == 0) return "";
    return fmt::format(" (at {}:{})", source_, src.begin.line);
  }

  void read_array(const TableSpec& t, const toml::node& node) {
    const toml::array* elements = node.as_array();
    if (!elements || (!elements->empty() && !node.is_array_of_tables()))
      throw InputError(t.name, fmt::format("expected [[{}]] tables, got {}{}", t.name, describe(node),
                                           where(t.name, node)));
    if (t.name == "disk") def_.world.disks.resize(elements->size());
    if (t.name == "stage") def_.stages.resize(elements->size());
    for (std::size_t i = 0; i < elements->size(); ++i)
      read_table(t, *(*elements)[i].as_table(), fmt::format("{}[{}]", t.name, i), i);
  }

  // The keys a table (or array element) accepts: for a stage, those of its kind.
  std::vector<const KeySpec*> accepted_keys(const TableSpec& t, const toml::table& tbl,
                                            const std::string& prefix, std::string& stage_kind) {
    if (t.name != "stage") return reg_.keys_of(t.name);
    const toml::node* kind_node = tbl.get("kind");
    const KeySpec* kind_spec = reg_.find_key("stage", "kind");
    const std::string path = prefix + ".kind";
    if (!kind_node)
      throw InputError(path, fmt::format("missing; expected {}", expectation(*kind_spec)));
    const std::string* kind = kind_node->is_string() ? &kind_node->as_string()->get() : nullptr;
    if (!kind || !reg_.find_stage_kind(*kind))
      throw InputError(path, fmt::format("expected {}, got {}{}", expectation(*kind_spec), describe(*kind_node),
                                         where(path, *kind_node)));
    stage_kind = *kind;
    return reg_.stage_keys_of(*kind);
  }

  void read_table(const TableSpec& t, const toml::table& tbl, const std::string& prefix, std::size_t index) {
    std::string stage_kind;
    const std::vector<const KeySpec*> accepted = accepted_keys(t, tbl, prefix, stage_kind);
    std::set<std::string> seen;
    for (auto&& [k, node] : tbl) {
      const std::string key(k.str());
      const std::string path = prefix + "." + key;
      const KeySpec* spec = nullptr;
      for (const KeySpec* a : accepted)
        if (a->key == key) spec = a;
      if (!spec) {
        if (!stage_kind.empty() && reg_.find_key("stage", key))
          throw InputError(path, fmt::format("not a key of a \"{}\" stage{}; it has: {}", stage_kind,
                                             where(path, node), join(names_of(accepted))));
        throw InputError(path, fmt::format("unknown key{}; {} has: {}", where(path, node), table_header(t),
                                           join(names_of(accepted))));
      }
      const KeyValue value = convert(*spec, node, path);
      try {
        spec->set(def_, index, value);
      } catch (const ValueRejected& e) {
        throw InputError(path, fmt::format("expected {}, got {}{}", e.what(), describe(node), where(path, node)));
      }
      seen.insert(key);
    }
    for (const KeySpec* a : accepted)
      if (a->required && !seen.count(a->key))
        throw InputError(prefix + "." + a->key, fmt::format("missing{}; expected {}",
                                                            t.is_array ? "" : " in " + table_header(t),
                                                            expectation(*a)));
  }

  KeyValue convert(const KeySpec& spec, const toml::node& node, const std::string& path) const {
    auto wrong = [&](const std::string& extra = "") {
      return InputError(path, fmt::format("expected {}, got {}{}{}", expectation(spec), describe(node), extra,
                                          where(path, node)));
    };
    auto number_of = [&](const toml::node& n, double& out) {
      if (const auto* i = n.as_integer()) out = static_cast<double>(i->get());
      else if (const auto* f = n.as_floating_point()) out = f->get();
      else return false;
      return std::isfinite(out);
    };
    auto in_range = [&](double v) {
      if (!spec.range.contains(v)) throw wrong();
    };
    switch (spec.type) {
      case ValueType::Number: {
        double v = 0.0;
        if (!number_of(node, v)) throw wrong();
        in_range(v);
        return v;
      }
      case ValueType::Integer: {
        const auto* i = node.as_integer();
        if (!i) throw wrong(node.is_floating_point() ? " (write an integer: no decimal point, no exponent)" : "");
        in_range(static_cast<double>(i->get()));
        return static_cast<std::int64_t>(i->get());
      }
      case ValueType::Boolean: {
        const auto* b = node.as_boolean();
        if (!b) throw wrong();
        return b->get();
      }
      case ValueType::String: {
        const auto* s = node.as_string();
        if (!s) throw wrong();
        if (!spec.choices.empty()) {
          bool ok = false;
          for (const auto& c : spec.choices) ok = ok || c == s->get();
          if (!ok) throw wrong();
        }
        return std::string(s->get());
      }
      case ValueType::Vector2: {
        const auto* a = node.as_array();
        Vec2 v;
        if (!a || a->size() != 2 || !number_of(*a->get(0), v.x) || !number_of(*a->get(1), v.y)) throw wrong();
        return v;
      }
    }
    throw wrong();
  }

  // Checks on the case as a whole (those on the world as a whole, e.g. the
  // walls' order, overlaps, are the core's), then the derived settings: the
  // generated sample, the stages' core kinds, the protocol's scales.
  void check_whole(const toml::table& root) {
    if (def_.sample_from) {
      read_sample_start(root);
    } else if (def_.sample) {
      if (!def_.world.disks.empty())
        throw InputError("sample", "the case has both [sample] and [[disk]] tables; a case holds one of them");
      // The sample defines the box (generate_sample): the walls and width of [world] would be overwritten.
      if (const toml::table* world = root["world"].as_table())
        for (const char* key : {"periodic_width", "bottom_wall", "top_wall"})
          if (world->contains(key))
            throw InputError(std::string("world.") + key,
                             "not allowed with [sample]: the sample defines the box (width = grid width, walls "
                             "at y = 0 and at the grid height)");
      // Before any allocation: a sample too large for this machine fails now.
      check_memory(radius_stats(*def_.sample), def_.world.step, def_.world.kinetics, "sample.n",
                   machine_memory_bytes());
      generate_sample(*def_.sample, def_.world);  // throws InputError naming sample.KEY
    } else if (!def_.world.disks.empty()) {
      check_memory(radius_stats(def_.world.disks), def_.world.step, def_.world.kinetics, "disk",
                   machine_memory_bytes());
    }
    if (def_.world.disks.empty() && !def_.start)
      throw InputError("disk", "the case defines no disks; expected at least one [[disk]] table or a [sample]");
    if (def_.stages.empty())
      throw InputError("stage", "the case has no stage; expected at least one [[stage]] table "
                                "(e.g. kind = \"steps\", steps = 100)");
    bool protocol = false;
    for (std::size_t i = 0; i < def_.stages.size(); ++i) {
      StageDef& st = def_.stages[i];
      if (!is_protocol_kind(st.kind)) continue;
      protocol = true;
      st.spec.kind = protocol_kind(st.kind);
      const WorldDef& w = def_.world;
      if (!w.periodic_width || !w.bottom_wall || !w.top_wall)
        throw InputError(fmt::format("stage[{}].kind", i),
                         fmt::format("stage kind \"{}\" needs a periodic box with two walls: a [sample], or "
                                     "world.periodic_width, bottom_wall and top_wall",
                                     st.kind));
    }
    if (protocol && !(def_.stress_scale_pa > 0.0))
      throw InputError("world.stress_scale", "the protocol's stages need a stress scale > 0 Pa (sigma* = "
                                             "sigma_wall / stress_scale)");
    def_.laws.stress_scale = def_.stress_scale_pa;
    def_.laws.d_mean = def_.start    ? def_.start->d_mean
                       : def_.sample ? def_.sample->d_mean
                                     : mean_diameter(def_.world);
    check_step_fractions();
    check_first_step_of_case();
  }

  // The protocol stages' rule dt = step_fraction <d> / v_ref moves a disk at
  // the reference speed by step_fraction <d> per step: at most the smallest radius.
  void check_step_fractions() const {
    double r_min = HUGE_VAL;
    if (def_.start)
      for (double r : def_.start->world->disks.r) r_min = std::min(r_min, r);
    for (const DiskDef& d : def_.world.disks) r_min = std::min(r_min, d.r);
    const double d_mean = def_.laws.d_mean;
    for (std::size_t i = 0; i < def_.stages.size(); ++i) {
      const StageSpec& spec = def_.stages[i].spec;
      if (!is_protocol_kind(def_.stages[i].kind) || !(spec.step_fraction > 0.0) || spec.dt > 0.0) continue;
      if (spec.step_fraction * d_mean <= r_min) continue;
      throw InputError(fmt::format("stage[{}].step_fraction", i),
                       fmt::format("got {}: a step would move a disk at the stage's reference speed by {} <d> = "
                                   "{} m, more than the smallest radius ({} m): contacts would be missed; "
                                   "expected at most {:.3g}",
                                   spec.step_fraction, spec.step_fraction, spec.step_fraction * d_mean, r_min,
                                   r_min / d_mean));
    }
  }

  // The first stage's time step against the smallest disk, where it is known
  // before the run: solver.dt for a "steps" stage, stage.dt if given.
  void check_first_step_of_case() const {
    const StageDef& first = def_.stages.front();
    double dt = 0.0;
    std::string key;
    if (first.kind == "steps") {
      dt = def_.world.step.dt;
      key = "solver.dt";
    } else if (first.spec.dt > 0.0) {
      dt = first.spec.dt;
      key = "stage[0].dt";
    } else {
      return;  // the stage's rule: step_fraction <d> per step at its reference speed
    }
    const Vec2 g = first.kind == "aggregate" ? Vec2{} : def_.world.gravity;  // aggregate: no gravity
    if (def_.start)
      check_first_step(starting_disks(*def_.start->world), g, dt, key);
    else
      check_first_step(starting_disks(def_.world.disks, def_.world.density), g, dt, key);
  }

  // [sample] from = "DIR": the final state of an earlier run (DIR/checkpoint.bin).
  void read_sample_start(const toml::table& root) {
    namespace fs = std::filesystem;
    if (const toml::table* sample = root["sample"].as_table())
      for (auto&& [k, node] : *sample)
        if (k.str() != "from")
          throw InputError("sample." + std::string(k.str()),
                           fmt::format("not allowed with sample.from{}: the sample is the saved state of the "
                                       "earlier run; [sample] then holds only `from`",
                                       where("sample." + std::string(k.str()), node)));
    if (!def_.world.disks.empty())
      throw InputError("sample.from", "the case has both [sample] from and [[disk]] tables; a case holds one of "
                                      "them");
    if (const toml::table* world = root["world"].as_table())
      for (const char* key : {"periodic_width", "bottom_wall", "top_wall", "density", "top_wall_mass"})
        if (world->contains(key))
          throw InputError(std::string("world.") + key,
                           "not allowed with sample.from: the saved state defines the box, the disks' masses "
                           "and the wall's mass");
    const std::string& text = *def_.sample_from;
    fs::path dir(text);
    if (dir.is_relative()) dir = base_dir_ / dir;
    const fs::path file = dir / "checkpoint.bin";
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw InputError("sample.from", fmt::format("'{}' ({}) is not a folder; expected the output folder of an "
                                                  "earlier run",
                                                  text, dir.string()));
    if (!fs::is_regular_file(file, ec))
      throw InputError("sample.from", fmt::format("no checkpoint {} (run the earlier case with [output] "
                                                  "checkpoint_every > 0)",
                                                  file.string()));
    if (!fs::is_regular_file(dir / "summary.json", ec))
      throw InputError("sample.from", fmt::format("the run in {} has not finished (no summary.json): its "
                                                  "checkpoint is not its final state; finish it first (--resume)",
                                                  dir.string()));
    std::ifstream in(file, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in || in.bad())
      throw InputError("sample.from", fmt::format("cannot read {}", file.string()));
    Checkpoint c;
    try {
      c = decode_checkpoint(bytes.str());
    } catch (const CheckpointError& e) {
      throw InputError("sample.from", fmt::format("cannot start from {}: {}", file.string(), e.what()));
    }
    const WorldState& w = c.world;
    if (w.disks.size() == 0 || w.disks.solver.size() != w.disks.size() + 2)
      throw InputError("sample.from", fmt::format("{} holds no usable disks", file.string()));
    try {
      check_world_state(w);
    } catch (const InputError& e) {
      throw InputError("sample.from", fmt::format("cannot start from {}: its state is inconsistent ({})",
                                                  file.string(), e.what()));
    }
    start_verified_ = c.verified;
    if (c.book.stage_begun)
      throw InputError("sample.from", fmt::format("{} was saved inside a stage, not at the end of the run",
                                                  file.string()));
    SampleStart start;
    start.from = text;
    start.checkpoint = file;
    start.checkpoint_hash = checkpoint_content_hash(bytes.str());
    start.protocol = c.book.protocol;
    double sum = 0.0;
    for (double r : w.disks.r) sum += 2.0 * r;
    start.d_mean = sum / static_cast<double>(w.disks.size());
    // The box of the saved state (the protocol stages' check below reads it).
    if (w.periodic) def_.world.periodic_width = w.width;
    if (w.bottom.present) def_.world.bottom_wall = w.bottom.y;
    if (w.top.present) def_.world.top_wall = w.top.y;
    def_.world.density = w.density;
    start.world = std::make_shared<const WorldState>(std::move(c.world));
    def_.start = std::move(start);
    def_.sample.reset();
  }

  static double mean_diameter(const WorldDef& w) {
    double sum = 0.0;
    for (const DiskDef& d : w.disks) sum += 2.0 * d.r;
    return w.disks.empty() ? 0.0 : sum / static_cast<double>(w.disks.size());
  }

  const KeyRegistry& reg_;
  std::string source_;
  const std::map<std::string, std::string>& origin_;
  std::filesystem::path base_dir_;  // the case file's folder: sample.from is relative to it
  CaseDef def_;
  bool start_verified_ = true;
};

}  // namespace

toml::table parse_toml(std::string_view toml_text, const std::string& source_name) {
  try {
    return toml::parse(toml_text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}", source_name, at.line, at.column),
                     fmt::format("TOML syntax error: {}", e.description()));
  }
}

void check_keys(const toml::table& root, const std::string& source_name,
                const std::map<std::string, std::string>& origin) {
  CaseReader(source_name, origin).read(root, false);
}

LoadedCase parse_case(std::string_view toml_text, const std::string& source_name,
                      const std::vector<std::string>& overrides) {
  toml::table root = parse_toml(toml_text, source_name);
  std::map<std::string, std::string> origin;
  for (const auto& text : overrides) apply_override(root, text, origin);
  return check_case(root, source_name, origin);
}

LoadedCase check_case(const toml::table& root, const std::string& source_name,
                      const std::map<std::string, std::string>& origin) {
  LoadedCase loaded;
  CaseReader reader(source_name, origin);
  loaded.def = reader.read(root);
  loaded.start_verified = reader.start_verified();
  // The state a `sample.from` case starts from is part of the case: its hash
  // is recorded (and so covered by the checkpoint's case hash: --resume
  // refuses to continue once the earlier run's checkpoint has changed).
  const auto resolved_text = [&](const toml::table& table) {
    std::ostringstream resolved;
    resolved << toml::toml_formatter(table) << '\n';
    if (loaded.def.start)
      resolved << fmt::format("# sample.from: {} (FNV-1a 64 of its bytes: {:016x})\n", "checkpoint.bin",
                              loaded.def.start->checkpoint_hash);
    return resolved.str();
  };
  loaded.resolved_toml = resolved_text(root);
  loaded.case_hash_as_spelled = case_hash(loaded.resolved_toml);
  loaded.case_hash = loaded.case_hash_as_spelled;
  if (loaded.def.start) {
    toml::table by_content = root;  // the folder named by what it holds, not by how its path is written
    by_content["sample"].as_table()->insert_or_assign("from", "(the checkpoint.bin below)");
    loaded.case_hash = case_hash(resolved_text(by_content));
  }
  return loaded;
}

std::string read_case_text(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(name, "is a directory; expected a case file (TOML)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name, fmt::format("cannot read the case file ({})", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(name, "cannot read the case file (read error)");
  return text.str();
}

LoadedCase load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return parse_case(read_case_text(file), file.string(), overrides);
}

}  // namespace cemcd::cli
