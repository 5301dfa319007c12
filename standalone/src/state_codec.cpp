// The field lists of the core's state (cemcd/state_codec.hpp).
#include "cemcd/state_codec.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "cemcd/solver_settings.hpp"

namespace cemcd {

// Every saved struct is listed field by field below, once, for writing and
// reading alike. The sizes guard against a field added to a core struct and
// forgotten here: when one fails, add the field to its fields() and bump
// kStateVersion.
#if defined(__x86_64__) || defined(__aarch64__)
static_assert(sizeof(Vec2) == 16);
static_assert(sizeof(Wall) == 48);
static_assert(sizeof(ContactLaw) == 32);
static_assert(sizeof(BondKinetics) == 24);
static_assert(sizeof(StepSettings) == 16);
static_assert(sizeof(BondSettings) == 8);
static_assert(sizeof(SolverSettings) == 104);
static_assert(sizeof(SolverBody) == 56);
static_assert(sizeof(ExternalLoad) == 32);
static_assert(sizeof(Disks) == 8 * sizeof(std::vector<double>));
static_assert(sizeof(Contact) == 64);
static_assert(sizeof(Counters) == 64);
static_assert(sizeof(BondBreak) == 32);
static_assert(sizeof(StageProgress) == 144);
static_assert(sizeof(ProtocolState) == 16);
static_assert(sizeof(StageSpec) == 96);
static_assert(sizeof(ProtocolLaws) == 3 * sizeof(ContactLaw) + 16);
#endif

template <class A> void fields(A& a, Vec2& v) { a(v.x); a(v.y); }
template <class A> void fields(A& a, Wall& w) {
  a(w.present); a(w.y); a(w.x_shift); a(w.mode); a(w.sigma); a(w.mass);
}
template <class A> void fields(A& a, ContactLaw& l) { a(l.h); a(l.sigma_a); a(l.mu_s); a(l.mu_r); }
template <class A> void fields(A& a, BondKinetics& k) {
  a(k.delta_c); a(k.omega); a(k.creation);
  if (a.version() >= 7) a(k.rupture);  // versions 4-6: displacement
}
// The solver's settings, in the table's order (cemcd/solver_settings.hpp:
// each entry names the version that first holds it; older versions read
// as the default).
// All three groups in one run, where the state's SolverSettings was before
// the split: the bytes of every version stay.
template <class A> void fields(A& a, Settings& s) {
  for (const SolverSettingSpec& spec : solver_setting_specs()) {
    if (a.version() < spec.since) continue;
    switch (spec.type) {
      case SolverSettingSpec::Type::Number: a(setting_number(s, spec)); break;
      case SolverSettingSpec::Type::Integer: a(setting_integer(s, spec)); break;
      case SolverSettingSpec::Type::Method: a(s.solver.method); break;
    }
  }
}
template <class A> void fields(A& a, SolverBody& b) {
  a(b.vx); a(b.vy); a(b.w); a(b.imx); a(b.imy); a(b.iI); a(b.r);
}
template <class A> void fields(A& a, ExternalLoad& l) { a(l.body); a(l.fx); a(l.fy); a(l.torque); }
template <class A> void fields(A& a, Disks& d) {
  a(d.id); a(d.x); a(d.y); a(d.theta); a(d.r); a(d.flags); a(d.solver); a(d.loads);
}
template <class A> void fields(A& a, Contact& c) {
  a(c.i); a(c.j); a(c.shift); a(c.bonded); a(c.anchor); a(c.gap0); a(c.impulse); a(c.point_b); a(c.ref_a);
  a(c.creep_t); a(c.creep_r);
}
template <class A> void fields(A& a, Counters& c) {
  a(c.step); a(c.time); a(c.drift); a(c.rebuilds); a(c.bonds_formed); a(c.bonds_broken);
  a(c.unconverged_steps); a(c.next_reorder);
}
template <class A> void fields(A& a, BondBreak& b) { a(b.x); a(b.y); a(b.nx); a(b.ny); a(b.cause); }
template <class A> void fields(A& a, WorldState& s) {
  a(s.gravity); a(s.density); a(s.periodic); a(s.width); a(s.bottom); a(s.top); a(s.bonded_law);
  a(s.unbonded_law); a(s.kinetics);
  Settings settings = settings_of(s);
  a(settings);
  if constexpr (std::is_same_v<A, FieldReader>) {
    s.step = settings.step;
    s.bond = settings.bond;
    s.solver = settings.solver;
  }
  a(s.disks); a(s.contacts); a(s.counters);
  if (a.version() >= 10) a(s.last_breaks);  // versions 4-9: none
}
template <class A> void fields(A& a, StageProgress& p) {
  a(p.kind); a(p.steps); a(p.time0); a(p.dt); a(p.sigma_wall); a(p.v_ref); a(p.ke0); a(p.calm_steps);
  a(p.done); a(p.timed_out); a(p.height0); a(p.x_shift0); a(p.v_wall); a(p.attached); a(p.x_start);
  a(p.y_start);
}
template <class A> void fields(A& a, ProtocolState& p) {
  a(p.test_started); a(p.creep_saved); a(p.creep_correction);
}
template <class A> void fields(A& a, StageSpec& s) {
  a(s.kind); a(s.sigma_star); a(s.gamma_max); a(s.max_time); a(s.dt); a(s.step_fraction); a(s.ke_ratio);
  a(s.speed_tol); a(s.force_tol); a(s.window_steps); a(s.rate); a(s.max_height_ratio);
}
template <class A> void fields(A& a, ProtocolLaws& l) {
  a(l.construction); a(l.initial); a(l.residual); a(l.stress_scale); a(l.d_mean);
}

template void fields(FieldWriter&, WorldState&);
template void fields(FieldReader&, WorldState&);
template void fields(FieldWriter&, StageProgress&);
template void fields(FieldReader&, StageProgress&);
template void fields(FieldWriter&, ProtocolState&);
template void fields(FieldReader&, ProtocolState&);
template void fields(FieldWriter&, StageSpec&);
template void fields(FieldReader&, StageSpec&);
template void fields(FieldWriter&, ProtocolLaws&);
template void fields(FieldReader&, ProtocolLaws&);

std::uint32_t oldest_state_version(const Settings& settings) {
  std::uint32_t version = kStateVersionWithoutWarmStart;
  for (const SolverSettingSpec& spec : solver_setting_specs())
    if (spec.since > version && !solver_setting_is_default(settings, spec)) version = spec.since;
  return version;
}

std::uint32_t oldest_state_version(const WorldState& state) {
  const std::uint32_t v = oldest_state_version(settings_of(state));
  return state.last_breaks.empty() ? v : std::max(v, kStateVersionWithBreaks);
}

std::string encode_world_state(const WorldState& state, std::uint32_t version) {
  FieldWriter w(version);
  w(state);
  return std::move(w.writer().bytes());
}

WorldState decode_world_state(const std::string& bytes, std::uint32_t version) {
  if (version < kOldestStateVersion || version > kStateVersion)
    throw std::runtime_error("state format version " + std::to_string(version) + ", this cemcd reads versions " +
                             std::to_string(kOldestStateVersion) + " to " + std::to_string(kStateVersion));
  ByteReader r(bytes, 0, bytes.size());
  FieldReader read(r, version);
  WorldState s;
  read(s);
  if (!r.at_end()) throw std::runtime_error("the state holds more bytes than its format");
  return s;
}

}  // namespace cemcd
