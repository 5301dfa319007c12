// Measurements from a world's state: stress from contact forces (paper Eqs.
// 12-13), principal stresses, p*, q*, void ratio, coordination, bond counts;
// strains from the walls (Eq. 15), the sample height, the inertia number.
// Sign convention (soil mechanics): compression positive.
#pragma once

#include <optional>

#include "cemcd/world.hpp"

namespace cemcd {

// 2D Cauchy stress, Pa, compression positive.
struct Stress2 {
  double xx = 0.0, xy = 0.0, yx = 0.0, yy = 0.0;
};

struct Principal {
  double s1 = 0.0;     // major principal stress, Pa (s1 >= s3)
  double s3 = 0.0;     // minor principal stress, Pa
  double angle = 0.0;  // direction of s1 from the x axis, rad, in (-pi/2, pi/2]
};

// A horizontal slab [y_lo, y_hi) of the sample; disks count by their centre.
struct Slab {
  double y_lo = 0.0, y_hi = 0.0;  // m
};

// sigma_ab = -(1/V) sum_{p in V} sum_{c in p} f^c_a r^c_b, with f^c the force
// on p at c and r^c from p's centre to the contact point (Eqs. 12-13; the minus
// makes compression positive). Disk-wall contacts count on the disk's side.
// Whole sample if slab is empty; volume in m^2 (per unit thickness).
Stress2 stress_tensor(const World& world, double volume, std::optional<Slab> slab = std::nullopt);

// Principal stresses of the symmetric part.
Principal principal(const Stress2& s);

// p* = (s1 + s3) / (2 scale), q* = (s1 - s3) / (2 scale); scale = h*sigma_a, Pa (Eq. 11).
double p_star(const Principal& p, double scale);
double q_star(const Principal& p, double scale);

// Area between the walls over the periodic width, m^2; empty if the world has
// no two walls or is not periodic.
std::optional<double> sample_volume(const World& world);

// Total disk area, m^2 (within the slab if given: disks counted by centre).
double solid_area(const World& world, std::optional<Slab> slab = std::nullopt);

// e = V_voids / V_particles = V / V_p - 1.
double void_ratio(double volume, double solid_area);

struct ContactCounts {
  int contacts = 0;        // disk-disk and disk-wall contacts (World::contacts())
  int disk_contacts = 0;   // disk-disk only
  int bonded = 0;          // with an intact bond
  double coordination = 0.0;  // 2 * disk_contacts / number of disks with at least one contact
  double kappa = 0.0;      // bonded / contacts (0 if none)
};
ContactCounts count_contacts(const World& world, std::optional<Slab> slab = std::nullopt);

// The stress state of the sample between its walls: the stress tensor over
// the volume between the walls (Eqs. 12-13), the void ratio, and p*, q*
// (Eq. 11; only with a stress scale > 0, Pa). Empty without a sample volume
// (two walls and a periodic width).
struct SampleStress {
  Stress2 sigma;  // Pa
  double void_ratio = 0.0;
  std::optional<double> p_star, q_star;
};
std::optional<SampleStress> sample_stress(const World& world, double stress_scale_pa);

// Sample strains from the top wall, w.r.t. a reference height y_wall0 and the
// wall's displacement x_wall since the reference: eps_xx = 0,
// eps_yy = -(y_wall - y_wall0) / y_wall0 (compression positive),
// gamma = x_wall / y_wall,
// eps_1,3 = (eps_xx + eps_yy)/2 +- sqrt(((eps_xx - eps_yy)/2)^2 + (gamma/2)^2)
// (Eq. 15), eps_p = eps_1 + eps_3, eps_q = eps_1 - eps_3. All dimensionless.
struct WallStrain {
  double gamma = 0.0;
  double eps_yy = 0.0;
  double eps_p = 0.0;
  double eps_q = 0.0;
};
WallStrain wall_strain(double y_wall_m, double y_wall0_m, double x_wall_m);

// Height of the top wall above the bottom wall, m; empty without two walls
// (a stage has both: begin_stage checks).
std::optional<double> sample_height(const World& world);

// Imposed stress of the top wall, Pa, while it is stress-controlled.
std::optional<double> wall_sigma(const World& world);

// Inertia number I = v_wall / H * d / sqrt(|sigma| / rho) (v_wall m/s, H and
// d m, sigma Pa, rho kg/m^3); empty if sigma = 0, H <= 0 or rho <= 0.
std::optional<double> inertia_number(double v_wall, double height, double d_mean, double sigma, double rho);

// What the top wall says of the sample: its displacement and velocity, the
// imposed stress (/ scale; while stress-controlled) and the inertia number
// over the whole height, and with a strain reference y_wall0 (m) the height
// and the strains (Eq. 15). x_shift0: the wall's x_shift at the reference, m;
// stress_scale_pa <= 0: no sigma*. Empty without a top wall.
struct TopWallReading {
  double x_wall_m = 0.0;    // horizontal displacement since the reference
  double v_wall_m_s = 0.0;  // horizontal velocity
  std::optional<double> sigma_star;
  std::optional<double> inertia_number;
  std::optional<double> y_wall_m;  // height above the bottom wall (with a reference)
  std::optional<WallStrain> strain;
};
std::optional<TopWallReading> read_top_wall(const World& world, double x_shift0_m, std::optional<double> y_wall0_m,
                                            double stress_scale_pa, double d_mean_m);

}  // namespace cemcd
