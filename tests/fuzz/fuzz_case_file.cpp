// libFuzzer target: the case-file parser with --set overrides, then the
// World it defines (docs/reliability.md). The input is a case file; its
// lines "#set TABLE.KEY=VALUE" (TOML comments) are also given as --set
// overrides. Bad input must end in InputError; any other exception, a
// crash or a sanitizer report is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "case_file.hpp"
#include "cemcd/types.hpp"
#include "cemcd/world.hpp"

namespace {

std::vector<std::string> overrides_in(const std::string& text) {
  std::vector<std::string> sets;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    if (text.compare(at, 5, "#set ") == 0) sets.push_back(text.substr(at + 5, end - at - 5));
    at = end + 1;
  }
  return sets;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cemcd::cli::LoadedCase loaded = cemcd::cli::parse_case(text, "fuzz/case.toml", overrides_in(text));
    // The World and two steps, for cases small enough to step in microseconds.
    if (loaded.def.start || loaded.def.world.disks.size() > 400) return 0;
    cemcd::WorldDef def = loaded.def.world;
    def.solver.max_iter = std::min(def.solver.max_iter, 50);
    cemcd::World world(def);
    for (int k = 0; k < 2; ++k) world.step();
    (void)world.disks();
    (void)world.contacts();
    (void)world.kinetic_energy();
  } catch (const cemcd::InputError&) {
  }
  return 0;
}
