// World: construction (with the input checks), control, read-only views.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "bonds.hpp"
#include "cemcd/solver_settings.hpp"
#include "detect.hpp"
#include "geometry.hpp"
#include "impl.hpp"
#include "integrate.hpp"

namespace cemcd {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw InputError(key, what);
}

// A finite number in `in`, or an InputError naming `key`, the value and
// `what` (e.g. "a density > 0 kg/m^3").
void require_in(const std::string& key, double v, const Interval& in, const std::string& what) {
  require(std::isfinite(v) && in.contains(v), key, "got " + num(v) + ", expected " + what);
}

void check_law(const ContactLaw& law, const std::string& table) {
  namespace lb = law_bounds;
  require_in(table + ".h", law.h, lb::h, "a number " + lb::h.text());
  require_in(table + ".sigma_a", law.sigma_a, lb::sigma_a, "a stress " + lb::sigma_a.text() + " Pa");
  require_in(table + ".mu_s", law.mu_s, lb::mu_s, "a friction coefficient " + lb::mu_s.text());
  require_in(table + ".mu_r", law.mu_r, lb::mu_r, "a rolling friction coefficient " + lb::mu_r.text());
}

void check_kinetics(const BondKinetics& k) {
  namespace kb = kinetics_bounds;
  require_in("contact.delta_c", k.delta_c, kb::delta_c, "a creation gap / l " + kb::delta_c.text());
  require_in("contact.omega", k.omega, kb::omega, "a rupture zone radius / l " + kb::omega.text());
}

// The solver settings, as set at construction or later (set_solver: a
// `sample.from` case's settings, a YADE engine's attributes): the table's
// bounds (cemcd/solver_settings.hpp).
void check_solver(const SolverSettings& s) { check_solver_settings(s); }

void check_definition(const WorldDef& def) {
  require(std::isfinite(def.gravity.x) && std::isfinite(def.gravity.y), "world.gravity",
          "expected two finite numbers (m/s^2)");
  namespace wb = world_bounds;
  require_in("world.density", def.density, wb::density, "a density " + wb::density.text() + " kg/m^3");
  if (def.periodic_width)
    require_in("world.periodic_width", *def.periodic_width, wb::periodic_width,
               "a width " + wb::periodic_width.text() + " m");
  if (def.bottom_wall) require(std::isfinite(*def.bottom_wall), "world.bottom_wall", "expected a finite y (m)");
  if (def.top_wall) require(std::isfinite(*def.top_wall), "world.top_wall", "expected a finite y (m)");
  if (def.bottom_wall && def.top_wall)
    require(*def.top_wall > *def.bottom_wall, "world.top_wall",
            "got " + num(*def.top_wall) + ", expected above bottom_wall = " + num(*def.bottom_wall));
  if (def.top_wall_mass)
    require_in("world.top_wall_mass", *def.top_wall_mass, wb::top_wall_mass,
               "a mass " + wb::top_wall_mass.text() + " kg/m");
  check_law(def.bonded_law, "contact");
  check_law(def.unbonded_law, "contact");
  check_kinetics(def.kinetics);
  check_solver(def.solver);

  double rmax = 0.0;
  for (std::size_t k2 = 0; k2 < def.disks.size(); ++k2) {
    const DiskDef& d = def.disks[k2];
    const std::string key = "disk[" + std::to_string(k2) + "]";
    require(std::isfinite(d.r) && d.r > 0.0, key + ".r", "got " + num(d.r) + ", expected a radius > 0 m");
    require(std::isfinite(d.x), key + ".x", "expected a finite position (m)");
    require(std::isfinite(d.y), key + ".y", "expected a finite position (m)");
    require(std::isfinite(d.theta), key + ".theta", "expected a finite angle (rad)");
    require(std::isfinite(d.vx) && std::isfinite(d.vy), key + ".vx", "expected a finite velocity (m/s)");
    require(std::isfinite(d.w), key + ".w", "expected a finite angular velocity (rad/s)");
    require(std::isfinite(d.fx) && std::isfinite(d.fy), key + ".fx", "expected a finite force (N/m)");
    require(std::isfinite(d.torque), key + ".torque", "expected a finite torque (N)");
    constexpr double kTol = 1e-9;  // m, as for overlaps
    if (def.bottom_wall)
      require(d.y - d.r >= *def.bottom_wall - kTol, key + ".y",
              "disk " + std::to_string(k2) + " (y=" + num(d.y) + ", r=" + num(d.r) +
                  ") extends below the bottom wall at y=" + num(*def.bottom_wall));
    if (def.top_wall)
      require(d.y + d.r <= *def.top_wall + kTol, key + ".y",
              "disk " + std::to_string(k2) + " (y=" + num(d.y) + ", r=" + num(d.r) +
                  ") extends above the top wall at y=" + num(*def.top_wall));
    rmax = std::max(rmax, d.r);
  }
  if (def.periodic_width && !def.disks.empty())
    require(*def.periodic_width > 2.0 * (2.0 * rmax) * (1.0 + def.solver.verlet_margin), "world.periodic_width",
            "got " + num(*def.periodic_width) + ", expected more than twice the largest diameter (" +
                num(2.0 * rmax) + " m) plus the detection margin");
}

}  // namespace

World::World(const WorldDef& def) : impl_(std::make_unique<Impl>()) {
  check_definition(def);
  WorldState& s = impl_->s;
  s.gravity = def.gravity;
  s.density = def.density;
  s.periodic = def.periodic_width.has_value();
  s.width = s.periodic ? *def.periodic_width : 0.0;
  s.bottom.present = def.bottom_wall.has_value();
  s.bottom.y = def.bottom_wall.value_or(0.0);
  s.top.present = def.top_wall.has_value();
  s.top.y = def.top_wall.value_or(0.0);
  s.bonded_law = def.bonded_law;
  s.unbonded_law = def.unbonded_law;
  s.kinetics = def.kinetics;
  s.solver = def.solver;
  Disks& d = s.disks;
  const std::size_t n = def.disks.size();
  double sum_d = 0.0, xmin = 1e300, xmax = -1e300;
  // Exact capacities (push_back would leave up to 2x).
  d.id.reserve(n);
  d.x.reserve(n);
  d.y.reserve(n);
  d.theta.reserve(n);
  d.r.reserve(n);
  d.flags.reserve(n);
  d.solver.reserve(n + 2);
  for (std::size_t k = 0; k < n; ++k) {
    const DiskDef& dd = def.disks[k];
    d.id.push_back(static_cast<std::int32_t>(k));
    d.x.push_back(dd.x);
    d.y.push_back(dd.y);
    d.theta.push_back(dd.theta);
    d.r.push_back(dd.r);
    d.flags.push_back(dd.fixed ? kFixed : 0);
    SolverBody b;
    b.vx = dd.fixed ? 0.0 : dd.vx;
    b.vy = dd.fixed ? 0.0 : dd.vy;
    b.w = dd.fixed ? 0.0 : dd.w;
    d.solver.push_back(b);
    if (dd.fx != 0.0 || dd.fy != 0.0 || dd.torque != 0.0)
      d.loads.push_back(ExternalLoad{static_cast<std::int32_t>(k), dd.fx, dd.fy, dd.torque});
    sum_d += 2.0 * dd.r;
    xmin = std::min(xmin, dd.x - dd.r);
    xmax = std::max(xmax, dd.x + dd.r);
  }
  const double d_mean = n ? sum_d / static_cast<double>(n) : 0.0;
  const double span = s.periodic ? s.width : (n ? xmax - xmin : 0.0);
  s.top.mass = def.top_wall_mass.value_or(s.density * span * d_mean);
  detail::update_inverse_masses(s);

  const detail::Overlap worst = detail::largest_overlap(s);
  if (worst.overlap > 1e-9)
    throw InputError("disk[" + std::to_string(worst.i) + "]",
                     "disk " + std::to_string(worst.i) + " overlaps disk " + std::to_string(worst.j) + " by " +
                         num(worst.overlap) + " m at the start (at most 1e-9 m allowed)");

  detail::rebuild_contacts(s);  // sorts disks into cell order first
  impl_->neighbours_valid = true;
  if (s.kinetics.creation != BondCreation::Never) detail::form_bonds(s, false);
}

World::World(WorldState state) : impl_(std::make_unique<Impl>()) {
  impl_->s = std::move(state);
  if (impl_->s.disks.solver.size() != impl_->s.disks.size() + 2)
    throw InputError("state", "solver bodies do not match the disks");
  // The neighbour list is part of the state: keep it as saved so that a
  // resumed run continues exactly as the uninterrupted one.
  impl_->neighbours_valid = true;
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::set_laws(const ContactLaw& bonded, const ContactLaw& unbonded) {
  check_law(bonded, "bonded");
  check_law(unbonded, "unbonded");
  impl_->s.bonded_law = bonded;
  impl_->s.unbonded_law = unbonded;
}
void World::set_kinetics(const BondKinetics& k) {
  check_kinetics(k);
  WorldState& s = impl_->s;
  if (k.rupture != s.kinetics.rupture) {
    // The creep fields change meaning (types.hpp, BondRupture): a step's
    // creep to steer back, or the plastic zone's shift. Into plastic: the
    // zone starts where it is (the last step's creep is dropped). Out of it:
    // the shift goes into the zone's centre, so that the displacement
    // counted so far is kept.
    for (Contact& c : s.contacts) {
      if (c.bonded && s.kinetics.rupture == BondRupture::Plastic) {
        c.ref_a[0] += c.creep_t;
        c.ref_a[1] += c.creep_r;
      }
      c.creep_t = c.creep_r = 0.0f;
    }
  }
  s.kinetics = k;
}
void World::set_solver(const SolverSettings& st) {
  check_solver(st);
  WorldState& s = impl_->s;
  // Stored impulses are forces x dt: rescale them so that the reported forces
  // and the next warm start stay the same when the time step changes.
  if (st.dt != s.solver.dt && s.solver.dt > 0.0) {
    const double k = st.dt / s.solver.dt;
    for (Contact& c : s.contacts)
      for (double& p : c.impulse) p *= k;
  }
  s.solver = st;
}
void World::set_gravity(Vec2 g) { impl_->s.gravity = g; }

int World::bond_close_pairs() {
  impl_->s.counters.bonds_formed += 0;
  return detail::form_bonds(impl_->s, true);
}

void World::break_all_bonds() {
  for (Contact& c : impl_->s.contacts) c.bonded = 0;
}

void World::set_top_wall_stress(double sigma_pa) {
  WorldState& s = impl_->s;
  if (!s.top.present) throw InputError("world.top_wall", "a stress-controlled top wall needs a top wall");
  if (!s.periodic)
    throw InputError("world.periodic_width", "a stress-controlled top wall needs a periodic width");
  s.top.mode = WallMode::Stress;
  s.top.sigma = sigma_pa;
  detail::update_inverse_masses(s);
}
void World::hold_top_wall() {
  impl_->s.top.mode = WallMode::Fixed;
  detail::update_inverse_masses(impl_->s);
}
void World::set_top_wall_mass(double kg_per_m) {
  impl_->s.top.mass = kg_per_m;
  detail::update_inverse_masses(impl_->s);
}
void World::set_top_wall_velocity_x(double vx) {
  impl_->s.disks.solver[impl_->s.disks.size() + 1].vx = vx;
}

int World::attach_disks_touching_walls() {
  WorldState& s = impl_->s;
  int attached = 0;
  for (const Contact& c : s.contacts) {
    if (c.j >= 0) continue;
    const detail::PairGeometry g = detail::pair_geometry(s, c);
    const bool touching = c.bonded || g.gap < s.kinetics.delta_c * g.l || c.impulse[0] != 0.0;
    if (!touching) continue;
    std::uint8_t& f = s.disks.flags[c.i];
    if (f & (kFixed | kOnBottomWall | kOnTopWall)) continue;
    f |= (c.j == kBottomWall) ? kOnBottomWall : kOnTopWall;
    SolverBody& b = s.disks.solver[c.i];
    b.vx = b.vy = b.w = 0.0;
    ++attached;
  }
  detail::update_inverse_masses(s);
  return attached;
}

void World::detach_disks_from_walls() {
  WorldState& s = impl_->s;
  const std::size_t n = s.disks.size();
  for (std::size_t k = 0; k < n; ++k) {
    std::uint8_t& f = s.disks.flags[k];
    if (!(f & (kOnBottomWall | kOnTopWall))) continue;
    const SolverBody& wall = s.disks.solver[(f & kOnBottomWall) ? n : n + 1];
    s.disks.solver[k].vx = wall.vx;
    s.disks.solver[k].vy = wall.vy;
    s.disks.solver[k].w = 0.0;
    f &= static_cast<std::uint8_t>(~(kOnBottomWall | kOnTopWall));
  }
  detail::update_inverse_masses(s);
}

void World::zero_velocities() {
  Disks& d = impl_->s.disks;
  for (std::size_t k = 0; k < d.size(); ++k) d.solver[k].vx = d.solver[k].vy = d.solver[k].w = 0.0;
}

const WorldState& World::state() const { return impl_->s; }
std::size_t World::n_disks() const { return impl_->s.disks.size(); }
double World::time() const { return impl_->s.counters.time; }
std::int64_t World::step_index() const { return impl_->s.counters.step; }
const StepReport& World::last_report() const { return impl_->report; }
double World::top_wall_vy() const { return impl_->s.disks.solver[impl_->s.disks.size() + 1].vy; }
double World::top_wall_force_y() const { return impl_->top_wall_force_y; }

std::vector<DiskView> World::disks() const {
  const WorldState& s = impl_->s;
  const Disks& d = s.disks;
  std::vector<DiskView> out(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    const SolverBody& b = d.solver[detail::solver_index(d, static_cast<std::int32_t>(k))];
    DiskView v;
    v.id = d.id[k];
    v.x = s.periodic ? detail::wrap_x(d.x[k], s.width) : d.x[k];
    v.y = d.y[k];
    v.theta = d.theta[k];
    v.vx = b.vx;
    v.vy = b.vy;
    v.w = b.w;
    v.r = d.r[k];
    v.flags = d.flags[k];
    out[static_cast<std::size_t>(v.id)] = v;
  }
  return out;
}

std::vector<ContactView> World::contacts() const {
  const WorldState& s = impl_->s;
  const Disks& d = s.disks;
  const double dt = s.solver.dt;
  std::vector<ContactView> out;
  out.reserve(s.contacts.size());
  for (const Contact& c : s.contacts) {
    const detail::PairGeometry g = detail::pair_geometry(s, c);
    const bool loaded = c.impulse[0] != 0.0 || c.impulse[1] != 0.0 || c.impulse[2] != 0.0;
    if (!(c.bonded || loaded || g.gap <= 1e-9 * g.l)) continue;
    ContactView v;
    v.i = d.id[c.i];
    v.j = c.j < 0 ? c.j : d.id[c.j];
    v.n = {g.nx, g.ny};
    double fn = c.impulse[0] / dt, ft = c.impulse[1] / dt, mm = c.impulse[2] / dt;
    if (c.j >= 0 && v.j < v.i) {
      // Report with i < j by case-file id: the same contact seen from j.
      std::swap(v.i, v.j);
      v.n = {-g.nx, -g.ny};
      mm = -mm;
    }
    v.fn = fn;
    v.ft = ft;
    v.m = mm;
    v.gap = g.gap;
    v.l = g.l;
    v.bonded = c.bonded != 0;
    const double xi = d.x[c.i], yi = d.y[c.i];
    const double reach = g.ri + 0.5 * g.gap;
    Vec2 p{xi + reach * g.nx, yi + reach * g.ny};
    v.branch = c.j < 0 ? Vec2{2.0 * reach * g.nx, 2.0 * reach * g.ny} : Vec2{g.dx, g.dy};
    if (c.j >= 0 && v.i != d.id[c.i]) v.branch = {-v.branch.x, -v.branch.y};
    v.point = {s.periodic ? detail::wrap_x(p.x, s.width) : p.x, p.y};
    out.push_back(v);
  }
  std::sort(out.begin(), out.end(), [](const ContactView& a, const ContactView& b) {
    if (a.i != b.i) return a.i < b.i;
    return a.j < b.j;
  });
  return out;
}

double World::kinetic_energy() const {
  const WorldState& s = impl_->s;
  const Disks& d = s.disks;
  double e = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (d.flags[k] & (kFixed | kOnBottomWall | kOnTopWall)) continue;
    const SolverBody& b = d.solver[k];
    const double m = s.density * M_PI * d.r[k] * d.r[k];
    e += 0.5 * m * (b.vx * b.vx + b.vy * b.vy) + 0.25 * m * d.r[k] * d.r[k] * b.w * b.w;
  }
  return e;
}

}  // namespace cemcd
