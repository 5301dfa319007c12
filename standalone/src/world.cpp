// World: construction (with the input checks), control, read-only views.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <sstream>
#include <tuple>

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

// The [solver] settings, as set at construction or later (set_settings: a
// `sample.from` case's settings, a YADE engine's attributes): the table's
// bounds (cemcd/solver_settings.hpp).
void check_settings(const Settings& s) { check_solver_settings(s); }

// --- bounds that keep the step's arithmetic finite (docs/reliability.md) ---

// A positive double whose inverse is a positive double too, neither of them
// subnormal: masses, moments of inertia and their inverses (the solver's
// W blocks) keep their 53 bits.
bool invertible(double q) { return std::isnormal(q) && q > 0.0 && std::isnormal(1.0 / q); }

// Positions farther than this many smallest radii from the origin are
// resolved to worse than 1e-6 of that radius (2^32 x 2^-52 = 2^-20).
constexpr double kPositionRangeInRadii = 4294967296.0;

// Contact::shift counts periodic images in 16 bits: disks farther apart than
// 32767 widths cannot be paired, so none may start beyond half of that.
constexpr double kPeriodicRangeInWidths = 16383.0;

// Disk indices are 32-bit (Contact::i, j; the solver bodies add the two walls).
constexpr std::size_t kMaxDisks = std::size_t{1} << 30;

// A periodic x that the 16-bit image count of a contact can reach.
void check_within_images(const std::string& key, double x, double width) {
  const double range = kPeriodicRangeInWidths * width;
  require(std::abs(x) <= range, key,
          "got " + num(x) + " m, expected at most 16383 periodic widths (" + num(width) +
              " m) from the origin, within +-" + num(range) + " m: contacts count periodic images in 16 bits");
}

void check_density(double density) {
  require(std::isnormal(density) && density > 0.0, "world.density",
          "got " + num(density) + ", expected a density > 0 kg/m^3 that is a normal double (>= " + num(DBL_MIN) +
              "): the masses rho pi r^2 would vanish or lose their precision");
}

// The disk's mass and moment of inertia (and their inverses) are normal
// doubles, its kinetic energy and the acceleration of its load finite.
void check_disk_arithmetic(const std::string& key, double density, double r, Vec2 v, double w, Vec2 f,
                           double torque) {
  const double m = density * M_PI * r * r;
  const double inertia = 0.5 * m * r * r;
  if (!invertible(m) || !invertible(inertia)) {
    const double k = density * M_PI;
    const double lo = std::max(std::sqrt(DBL_MIN / k), std::pow(2.0 * DBL_MIN / k, 0.25));
    const double hi = std::min(std::sqrt(1.0 / (DBL_MIN * k)), std::pow(2.0 / (DBL_MIN * k), 0.25));
    throw InputError(key + ".r", "got " + num(r) + " m, for which the disk's mass (rho pi r^2 = " + num(m) +
                                     " kg/m) or moment of inertia (m r^2 / 2 = " + num(inertia) +
                                     " kg m) is not a normal double; expected a radius in [" + num(lo) + ", " +
                                     num(hi) + "] m at world.density = " + num(density) + " kg/m^3");
  }
  const double energy = 0.5 * m * (v.x * v.x + v.y * v.y) + 0.5 * inertia * w * w;
  require(std::isfinite(energy), key + ".vx",
          "the disk's kinetic energy overflows (speed " + num(std::hypot(v.x, v.y)) + " m/s, w " + num(w) +
              " rad/s, mass " + num(m) + " kg/m); expected a speed that keeps it finite");
  require(std::isfinite(f.x / m) && std::isfinite(f.y / m), key + ".fx",
          "the acceleration of the disk's load (f / m) overflows; expected a smaller force");
  require(std::isfinite(torque / inertia), key + ".torque",
          "the angular acceleration of the disk's load (torque / I) overflows; expected a smaller torque");
}

// A coordinate `v` (m) that doubles resolve to 1e-6 of the smallest radius.
void check_resolved(const std::string& key, double v, double r_min) {
  const double range = kPositionRangeInRadii * r_min;
  require(std::abs(v) <= range, key,
          "got " + num(v) + " m, expected at most 2^32 smallest radii (" + num(r_min) +
              " m) from the origin, within +-" + num(range) +
              " m: farther out, doubles resolve positions to worse than 1e-6 of that radius");
}

void check_definition(const WorldDef& def) {
  require(std::isfinite(def.gravity.x) && std::isfinite(def.gravity.y), "world.gravity",
          "expected two finite numbers (m/s^2)");
  namespace wb = world_bounds;
  require_in("world.density", def.density, wb::density, "a density " + wb::density.text() + " kg/m^3");
  check_density(def.density);
  require(def.disks.size() <= kMaxDisks, "disk",
          "got " + std::to_string(def.disks.size()) + " disks, expected at most 2^30 (32-bit indices)");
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
  if (def.top_wall_mass)
    require(invertible(*def.top_wall_mass), "world.top_wall_mass",
            "got " + num(*def.top_wall_mass) + " kg/m, expected a mass whose inverse is a normal double");
  check_law(def.bonded_law, "contact");
  check_law(def.unbonded_law, "contact");
  check_kinetics(def.kinetics);
  check_settings(settings_of(def));

  double rmax = 0.0, rmin = HUGE_VAL;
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
    check_disk_arithmetic(key, def.density, d.r, {d.vx, d.vy}, d.w, {d.fx, d.fy}, d.torque);
    rmax = std::max(rmax, d.r);
    rmin = std::min(rmin, d.r);
  }
  if (!def.disks.empty()) {
    for (std::size_t k2 = 0; k2 < def.disks.size(); ++k2) {
      const std::string key = "disk[" + std::to_string(k2) + "]";
      check_resolved(key + ".x", def.disks[k2].x, rmin);
      check_resolved(key + ".y", def.disks[k2].y, rmin);
    }
    if (def.periodic_width) {
      check_resolved("world.periodic_width", *def.periodic_width, rmin);
      for (std::size_t k2 = 0; k2 < def.disks.size(); ++k2)
        check_within_images("disk[" + std::to_string(k2) + "].x", def.disks[k2].x, *def.periodic_width);
    }
    if (def.bottom_wall) check_resolved("world.bottom_wall", *def.bottom_wall, rmin);
    if (def.top_wall) check_resolved("world.top_wall", *def.top_wall, rmin);
  }
  if (def.periodic_width && !def.disks.empty())
    require(*def.periodic_width > 2.0 * (2.0 * rmax) * (1.0 + def.step.verlet_margin), "world.periodic_width",
            "got " + num(*def.periodic_width) + ", expected more than twice the largest diameter (" +
                num(2.0 * rmax) + " m) plus the detection margin");
}

// --- a restored state (checkpoint, YADE save): consistent before any step ---

std::string disk_key(std::size_t k) { return "state: disk " + std::to_string(k); }

bool finite_body(const SolverBody& b) {
  return std::isfinite(b.vx) && std::isfinite(b.vy) && std::isfinite(b.w) && std::isfinite(b.imx) &&
         std::isfinite(b.imy) && std::isfinite(b.iI) && std::isfinite(b.r) && b.imx >= 0.0 && b.imy >= 0.0 &&
         b.iI >= 0.0 && b.r >= 0.0;
}

void check_wall(const Wall& w, const std::string& key) {
  require(std::isfinite(w.y) && std::isfinite(w.x_shift) && std::isfinite(w.sigma) && std::isfinite(w.mass) &&
              w.mass >= 0.0,
          key, "expected a finite y, x shift, stress and a mass >= 0");
  require(w.mode == WallMode::Fixed || w.mode == WallMode::Stress, key, "unknown wall mode");
}

void check_disks_of_state(const WorldState& s) {
  const Disks& d = s.disks;
  const std::size_t n = d.size();
  require(n <= kMaxDisks, "state", std::to_string(n) + " disks, at most 2^30 allowed");
  require(d.x.size() == n && d.y.size() == n && d.theta.size() == n && d.r.size() == n && d.flags.size() == n &&
              d.solver.size() == n + 2,
          "state", "the disks' arrays have different lengths");
  std::vector<bool> seen(n, false);
  double r_min = HUGE_VAL;
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t id = d.id[k];
    require(id >= 0 && static_cast<std::size_t>(id) < n && !seen[static_cast<std::size_t>(id)], disk_key(k),
            "id " + std::to_string(id) + " is not one of 0 to n-1 once each");
    seen[static_cast<std::size_t>(id)] = true;
    require(std::isfinite(d.r[k]) && d.r[k] > 0.0, disk_key(k), "expected a radius > 0 m");
    require(std::isfinite(d.x[k]) && std::isfinite(d.y[k]) && std::isfinite(d.theta[k]), disk_key(k),
            "expected a finite position and angle");
    require(d.flags[k] <= (kFixed | kOnBottomWall | kOnTopWall), disk_key(k), "unknown flags");
    require(finite_body(d.solver[k]), disk_key(k), "expected finite velocities and inverse masses >= 0");
    const SolverBody& b = d.solver[k];
    check_disk_arithmetic(disk_key(k), s.density, d.r[k], {b.vx, b.vy}, b.w, {}, 0.0);
    r_min = std::min(r_min, d.r[k]);
  }
  for (std::size_t k = n; k < n + 2; ++k)
    require(finite_body(d.solver[k]), "state: walls", "expected finite velocities and inverse masses >= 0");
  if (s.periodic && n > 0) {
    const double d_max = 2.0 * *std::max_element(d.r.begin(), d.r.end());
    require(s.width > 2.0 * d_max, "state: width",
            "got " + num(s.width) + " m, expected more than twice the largest diameter (" + num(d_max) + " m)");
  }
  for (std::size_t k = 0; k < n; ++k) {
    check_resolved(disk_key(k) + " x", d.x[k], r_min);
    check_resolved(disk_key(k) + " y", d.y[k], r_min);
    if (s.periodic) check_within_images(disk_key(k) + " x", d.x[k], s.width);
  }
  for (const ExternalLoad& l : d.loads) {
    require(l.body >= 0 && static_cast<std::size_t>(l.body) < n, "state: loads",
            "a load on disk " + std::to_string(l.body) + " of " + std::to_string(n));
    check_disk_arithmetic(disk_key(static_cast<std::size_t>(l.body)), s.density, d.r[l.body], {}, 0.0,
                          {l.fx, l.fy}, l.torque);
  }
}

void check_contacts_of_state(const WorldState& s) {
  const auto n = static_cast<std::int64_t>(s.disks.size());
  const Contact* last = nullptr;
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    const Contact& c = s.contacts[k];
    const std::string key = "state: contact " + std::to_string(k);
    require(c.i >= 0 && c.i < n, key, "disk " + std::to_string(c.i) + " of " + std::to_string(n));
    const bool wall = (c.j == kBottomWall && s.bottom.present) || (c.j == kTopWall && s.top.present);
    require(wall || (c.j > c.i && c.j < n), key,
            "joins disk " + std::to_string(c.i) + " to " + std::to_string(c.j) + " (expected a later disk of " +
                std::to_string(n) + " or a wall that is there)");
    require(s.periodic || c.shift == 0, key, "a periodic image in a world that is not periodic");
    require(c.bonded <= 1 && c.anchor <= 1, key, "bonded and anchor are 0 or 1");
    require(std::isfinite(c.impulse[0]) && std::isfinite(c.impulse[1]) && std::isfinite(c.impulse[2]) &&
                std::isfinite(c.gap0) && std::isfinite(c.point_b[0]) && std::isfinite(c.point_b[1]) &&
                std::isfinite(c.ref_a[0]) && std::isfinite(c.ref_a[1]) && std::isfinite(c.creep_t) &&
                std::isfinite(c.creep_r),
            key, "expected finite impulses and bond geometry");
    if (last)
      require(std::tie(last->i, last->j, last->shift) < std::tie(c.i, c.j, c.shift), key,
              "the contacts are not sorted by (i, j, shift) once each");
    last = &c;
  }
}

}  // namespace

void check_world_state(const WorldState& s) {
  require(std::isfinite(s.gravity.x) && std::isfinite(s.gravity.y), "state: gravity", "expected finite numbers");
  check_density(s.density);
  require(!s.periodic || (std::isfinite(s.width) && s.width > 0.0), "state: width",
          "expected a periodic width > 0 m");
  check_wall(s.bottom, "state: bottom wall");
  check_wall(s.top, "state: top wall");
  check_law(s.bonded_law, "state: bonded law");
  check_law(s.unbonded_law, "state: unbonded law");
  check_kinetics(s.kinetics);
  require(s.kinetics.creation == BondCreation::Never || s.kinetics.creation == BondCreation::Touching ||
              s.kinetics.creation == BondCreation::Always,
          "contact.bond", "unknown bond creation");
  require(s.kinetics.rupture == BondRupture::Displacement || s.kinetics.rupture == BondRupture::Plastic,
          "contact.rupture", "unknown bond rupture");
  check_settings(settings_of(s));
  check_disks_of_state(s);
  check_contacts_of_state(s);
  const Counters& c = s.counters;
  require(c.step >= 0 && std::isfinite(c.time) && std::isfinite(c.drift) && c.drift >= 0.0, "state: counters",
          "expected a step >= 0, a finite time and a drift >= 0");
}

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
  s.step = def.step;
  s.bond = def.bond;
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
  if (s.top.present)
    require(invertible(s.top.mass), "world.top_wall_mass",
            "the top wall's mass (default rho width <d> = " + num(s.top.mass) +
                " kg/m) is not a normal double with a normal inverse; set it");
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
  check_world_state(state);
  impl_->s = std::move(state);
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
void World::set_settings(const Settings& st) {
  check_settings(st);
  WorldState& s = impl_->s;
  // Stored impulses are forces x dt: rescale them so that the reported forces
  // and the next warm start stay the same when the time step changes.
  if (st.step.dt != s.step.dt && s.step.dt > 0.0) {
    const double k = st.step.dt / s.step.dt;
    for (Contact& c : s.contacts)
      for (double& p : c.impulse) p *= k;
  }
  s.step = st.step;
  s.bond = st.bond;
  s.solver = st.solver;
}
void World::set_solver(const SolverSettings& solver) {
  Settings st = settings_of(impl_->s);
  st.solver = solver;
  set_settings(st);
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
  const double dt = s.step.dt;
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
