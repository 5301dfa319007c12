// libFuzzer target: the case-file parser with --set overrides, then the
// World it defines and two steps of its first stage, as `cemcd run` takes
// them (docs/reliability.md). The input is a case file; its lines
// "#set TABLE.KEY=VALUE" (TOML comments) are also given as --set
// overrides. Bad input must end in InputError; any other exception, a
// crash or a sanitizer report is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "case_file.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/types.hpp"
#include "cemcd/world.hpp"
#include "fuzz_limits.hpp"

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
    // The World and two steps of the first stage, for cases small enough to step in milliseconds.
    if (loaded.def.start || loaded.def.world.disks.size() > 400) return 0;
    cemcd::WorldDef def = loaded.def.world;
    def.solver = cemcd::fuzz::capped(def.solver);
    cemcd::World world(def);
    const cemcd::cli::StageDef& first = loaded.def.stages.front();
    if (first.kind == "steps") {
      for (std::int64_t k = 0; k < std::min<std::int64_t>(first.steps, 2); ++k) world.step();
    } else {  // a protocol stage sets its own time step (its rule, or stage.dt)
      cemcd::ProtocolState protocol;
      cemcd::StageProgress p = cemcd::begin_stage(world, first.spec, loaded.def.laws, protocol);
      world.set_solver(cemcd::fuzz::capped(world.state().solver));
      for (int k = 0; k < 2 && !p.done; ++k) cemcd::advance_stage(world, first.spec, loaded.def.laws, p);
    }
    (void)world.disks();
    (void)world.contacts();
    (void)world.kinetic_energy();
  } catch (const cemcd::InputError&) {
  } catch (const cemcd::SimulationError&) {  // absurd inputs that pass their checks: refused with a message
  }
  return 0;
}
