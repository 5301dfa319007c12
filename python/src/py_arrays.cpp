#include "py_arrays.hpp"

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "cemcd/protocol.hpp"

namespace cemcd::py {
namespace {

// An object owning `value` on the heap, the base of the arrays that view it.
template <class T>
pb::capsule own(T&& value) {
  auto* held = new std::decay_t<T>(std::forward<T>(value));
  return pb::capsule(held, [](void* p) { delete static_cast<std::decay_t<T>*>(p); });
}

// A read-only array of n elements of type T, `stride` bytes apart, from
// `first`; `columns` > 0: n x columns, the columns sizeof(T) apart.
template <class T>
pb::array view(const pb::handle& base, const void* first, std::size_t n, std::size_t stride, std::size_t columns = 0) {
  static const double empty = 0.0;  // numpy wants a pointer even for no elements
  const void* ptr = n ? first : &empty;
  std::vector<pb::ssize_t> shape{static_cast<pb::ssize_t>(n)};
  std::vector<pb::ssize_t> strides{static_cast<pb::ssize_t>(stride)};
  if (columns) {
    shape.push_back(static_cast<pb::ssize_t>(columns));
    strides.push_back(static_cast<pb::ssize_t>(sizeof(T)));
  }
  pb::array a(pb::dtype::of<T>(), shape, strides, ptr, base);
  pb::detail::array_proxy(a.ptr())->flags &= ~pb::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// A field of the i-th struct of a vector: its address (0 elements: none).
template <class S>
const char* at(const std::vector<S>& v, std::size_t offset) {
  return v.empty() ? nullptr : reinterpret_cast<const char*>(v.data()) + offset;
}

pb::object optional(const std::optional<double>& v) { return v ? pb::object(pb::float_(*v)) : pb::none(); }

}  // namespace

pb::dict disk_arrays(const World& world) {
  std::vector<DiskView> disks = world.disks();
  const std::size_t n = disks.size();
  const pb::capsule base = own(std::move(disks));
  const auto& v = *static_cast<const std::vector<DiskView>*>(base.get_pointer());
  constexpr std::size_t s = sizeof(DiskView);
  pb::dict d;
  d["id"] = view<std::int32_t>(base, at(v, offsetof(DiskView, id)), n, s);
  d["x"] = view<double>(base, at(v, offsetof(DiskView, x)), n, s);
  d["y"] = view<double>(base, at(v, offsetof(DiskView, y)), n, s);
  d["theta"] = view<double>(base, at(v, offsetof(DiskView, theta)), n, s);
  d["vx"] = view<double>(base, at(v, offsetof(DiskView, vx)), n, s);
  d["vy"] = view<double>(base, at(v, offsetof(DiskView, vy)), n, s);
  d["w"] = view<double>(base, at(v, offsetof(DiskView, w)), n, s);
  d["r"] = view<double>(base, at(v, offsetof(DiskView, r)), n, s);
  d["flags"] = view<std::uint8_t>(base, at(v, offsetof(DiskView, flags)), n, s);
  return d;
}

pb::dict contact_arrays(const World& world) {
  std::vector<ContactView> contacts = world.contacts();
  const std::size_t n = contacts.size();
  const pb::capsule base = own(std::move(contacts));
  const auto& v = *static_cast<const std::vector<ContactView>*>(base.get_pointer());
  constexpr std::size_t s = sizeof(ContactView);
  pb::dict d;
  d["i"] = view<std::int32_t>(base, at(v, offsetof(ContactView, i)), n, s);
  d["j"] = view<std::int32_t>(base, at(v, offsetof(ContactView, j)), n, s);
  d["n"] = view<double>(base, at(v, offsetof(ContactView, n)), n, s, 2);
  d["point"] = view<double>(base, at(v, offsetof(ContactView, point)), n, s, 2);
  d["branch"] = view<double>(base, at(v, offsetof(ContactView, branch)), n, s, 2);
  d["fn"] = view<double>(base, at(v, offsetof(ContactView, fn)), n, s);
  d["ft"] = view<double>(base, at(v, offsetof(ContactView, ft)), n, s);
  d["m"] = view<double>(base, at(v, offsetof(ContactView, m)), n, s);
  d["gap"] = view<double>(base, at(v, offsetof(ContactView, gap)), n, s);
  d["l"] = view<double>(base, at(v, offsetof(ContactView, l)), n, s);
  d["bonded"] = view<bool>(base, at(v, offsetof(ContactView, bonded)), n, s);
  return d;
}

pb::dict state_arrays(const WorldState& state) {
  // The state and the case ids of each contact's bodies, owned together.
  struct Held {
    WorldState state;
    std::vector<std::int32_t> id_i, id_j;
  };
  Held held{state, {}, {}};
  for (const Contact& c : held.state.contacts) {
    held.id_i.push_back(held.state.disks.id[static_cast<std::size_t>(c.i)]);
    held.id_j.push_back(c.j < 0 ? c.j : held.state.disks.id[static_cast<std::size_t>(c.j)]);
  }
  const pb::capsule base = own(std::move(held));
  const Held& h = *static_cast<const Held*>(base.get_pointer());
  const Disks& disks = h.state.disks;
  const std::size_t n = disks.size();
  pb::dict d;
  d["id"] = view<std::int32_t>(base, disks.id.data(), n, sizeof(std::int32_t));
  d["x"] = view<double>(base, disks.x.data(), n, sizeof(double));
  d["y"] = view<double>(base, disks.y.data(), n, sizeof(double));
  d["theta"] = view<double>(base, disks.theta.data(), n, sizeof(double));
  d["r"] = view<double>(base, disks.r.data(), n, sizeof(double));
  d["flags"] = view<std::uint8_t>(base, disks.flags.data(), n, sizeof(std::uint8_t));
  // solver has the disks, then the bottom and the top wall: the first n are the disks'.
  constexpr std::size_t sb = sizeof(SolverBody);
  d["vx"] = view<double>(base, at(disks.solver, offsetof(SolverBody, vx)), n, sb);
  d["vy"] = view<double>(base, at(disks.solver, offsetof(SolverBody, vy)), n, sb);
  d["w"] = view<double>(base, at(disks.solver, offsetof(SolverBody, w)), n, sb);
  d["inv_mass"] = view<double>(base, at(disks.solver, offsetof(SolverBody, imy)), n, sb);
  d["inv_inertia"] = view<double>(base, at(disks.solver, offsetof(SolverBody, iI)), n, sb);

  const std::vector<Contact>& cs = h.state.contacts;
  const std::size_t k = cs.size();
  constexpr std::size_t sc = sizeof(Contact);
  pb::dict c;
  c["i"] = view<std::int32_t>(base, at(cs, offsetof(Contact, i)), k, sc);
  c["j"] = view<std::int32_t>(base, at(cs, offsetof(Contact, j)), k, sc);
  c["id_i"] = view<std::int32_t>(base, h.id_i.data(), k, sizeof(std::int32_t));
  c["id_j"] = view<std::int32_t>(base, h.id_j.data(), k, sizeof(std::int32_t));
  c["shift"] = view<std::int16_t>(base, at(cs, offsetof(Contact, shift)), k, sc);
  c["bonded"] = view<std::uint8_t>(base, at(cs, offsetof(Contact, bonded)), k, sc);
  c["anchor"] = view<std::uint8_t>(base, at(cs, offsetof(Contact, anchor)), k, sc);
  c["gap0"] = view<float>(base, at(cs, offsetof(Contact, gap0)), k, sc);
  c["impulse"] = view<double>(base, at(cs, offsetof(Contact, impulse)), k, sc, 3);
  c["point_b"] = view<float>(base, at(cs, offsetof(Contact, point_b)), k, sc, 2);
  c["ref_a"] = view<float>(base, at(cs, offsetof(Contact, ref_a)), k, sc, 2);
  c["creep_t"] = view<float>(base, at(cs, offsetof(Contact, creep_t)), k, sc);
  c["creep_r"] = view<float>(base, at(cs, offsetof(Contact, creep_r)), k, sc);

  pb::dict walls;
  for (const auto& [name, wall, body] : {std::tuple{"bottom", &h.state.bottom, n}, {"top", &h.state.top, n + 1}}) {
    pb::dict w;
    w["present"] = wall->present;
    w["y"] = wall->y;
    w["x_shift"] = wall->x_shift;
    w["stress_controlled"] = wall->mode == WallMode::Stress;
    w["sigma"] = wall->sigma;
    w["mass"] = wall->mass;
    if (body < disks.solver.size()) {
      w["vx"] = disks.solver[body].vx;
      w["vy"] = disks.solver[body].vy;
    }
    walls[name] = w;
  }
  const Counters& k0 = h.state.counters;
  pb::dict counters;
  counters["step"] = k0.step;
  counters["time"] = k0.time;
  counters["rebuilds"] = k0.rebuilds;
  counters["bonds_formed"] = k0.bonds_formed;
  counters["bonds_broken"] = k0.bonds_broken;
  counters["unconverged_steps"] = k0.unconverged_steps;

  pb::dict out;
  out["disks"] = d;
  out["contacts"] = c;
  out["walls"] = walls;
  out["counters"] = counters;
  out["periodic_width"] = h.state.periodic ? pb::object(pb::float_(h.state.width)) : pb::none();
  out["time"] = k0.time;
  out["step"] = k0.step;
  return out;
}

pb::dict observation_dict(const Observation& o) {
  pb::dict d;
  d["step"] = o.step;
  d["time"] = o.time_s;
  d["sxx"] = optional(o.sxx_pa);
  d["syy"] = optional(o.syy_pa);
  d["sxy"] = optional(o.sxy_pa);
  d["syx"] = optional(o.syx_pa);
  d["void_ratio"] = optional(o.void_ratio);
  d["p_star"] = optional(o.p_star);
  d["q_star"] = optional(o.q_star);
  d["gamma"] = optional(o.gamma);
  d["eps_p"] = optional(o.eps_p);
  d["eps_q"] = optional(o.eps_q);
  d["y_wall"] = optional(o.y_wall_m);
  d["x_wall"] = optional(o.x_wall_m);
  d["n_contacts"] = o.n_contacts;
  d["n_bonded"] = o.n_bonded;
  d["kappa"] = optional(o.kappa);
  d["coordination"] = o.coordination;
  d["iterations"] = o.iterations;
  d["residual_qm"] = o.residual_qm;
  d["residual_max"] = o.residual_max;
  d["converged"] = o.converged;
  d["kinetic_energy"] = o.kinetic_energy_j_per_m;
  d["bonds_formed"] = o.bonds_formed;
  d["bonds_broken"] = o.bonds_broken;
  d["sigma_star"] = optional(o.sigma_star);
  d["v_wall"] = optional(o.v_wall_m_s);
  d["wall_force_y"] = optional(o.wall_force_y);
  d["inertia_number"] = optional(o.inertia_number);
  return d;
}

pb::dict step_report_dict(const StepReport& r) {
  pb::dict d;
  d["iterations"] = r.iterations;
  d["converged"] = r.converged;
  d["residual_qm"] = r.residual_qm;
  d["residual_max"] = r.residual_max;
  d["n_constraints"] = r.n_constraints;
  d["n_open"] = r.n_open;
  d["n_stick"] = r.n_stick;
  d["n_slide"] = r.n_slide;
  d["n_roll"] = r.n_roll;
  d["bonds_broken"] = r.bonds_broken;
  d["bonds_formed"] = r.bonds_formed;
  d["velocity_estimate"] = r.velocity_estimate;
  return d;
}

pb::dict stage_progress_dict(const StageProgress& p) {
  pb::dict d;
  d["kind"] = stage_kind_name(p.kind);
  d["steps"] = p.steps;
  d["time0"] = p.time0;
  d["dt"] = p.dt;
  d["sigma_wall"] = p.sigma_wall;
  d["v_ref"] = p.v_ref;
  d["calm_steps"] = p.calm_steps;
  d["done"] = p.done;
  d["timed_out"] = p.timed_out;
  d["height0"] = p.height0;
  d["x_shift0"] = p.x_shift0;
  d["v_wall"] = p.v_wall;
  d["attached"] = p.attached;
  return d;
}

}  // namespace cemcd::py
