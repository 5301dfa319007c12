// Analysis of a shear test (docs/model.md, "Measurements"): the displacement profile by
// layers, the shear band from it, the yield point and the plastic strain
// increment at yield, the steady state. Pure functions on plain data.
#pragma once

#include <optional>
#include <vector>

#include "cemcd/protocol.hpp"

namespace cemcd {

// One horizontal layer of the sample, by the disks' centres.
struct Layer {
  double y_lo = 0.0, y_hi = 0.0;  // m
  double mean_dx = 0.0;           // mean horizontal displacement since the shear start, m
  double solid_area = 0.0;        // disk area inside the layer (exact circle-slab areas), m^2
  double volume = 0.0;            // layer area, m^2
  int n_disks = 0;
  int n_contacts = 0;             // contacts whose contact point lies in the layer
  int n_bonded = 0;
};

// Layers of height `layer_height` [m] from the bottom wall to the top wall.
std::vector<Layer> layer_profile(const World& world, const StageProgress& shear, double layer_height);

// Area of a disk (centre height yc, radius r) between heights a < b, m^2.
double disk_area_in_slab(double yc, double r, double a, double b);

// The shear band from the profile u(y) = <x>(y) / x_wall (0 at the bottom,
// 1 at the top): the rule is H = (y_90 - y_10) / 0.8, where y_10 and y_90 are
// the heights at which u first reaches 0.1 and 0.9 (linear interpolation
// between layer centres). A homogeneous (linear) profile gives H = the sample
// height; a step gives H of the order of a layer. The band is the slab of
// height H centred on (y_10 + y_90) / 2, clipped to the sample.
struct Band {
  double thickness = 0.0;     // H, m
  double y_lo = 0.0, y_hi = 0.0;  // m
  bool valid = false;         // false if the top wall has not moved
};
Band find_band(const std::vector<Layer>& layers, double x_wall);

// Void ratio and bonded fraction inside a slab, from the layers it covers
// (partial layers weighted by overlap).
struct SlabStats {
  double void_ratio = 0.0;
  double kappa = 0.0;  // bonded / contacts
};
SlabStats slab_stats(const std::vector<Layer>& layers, double y_lo, double y_hi);

// One row of a shear test's history.
struct ShearSample {
  double gamma = 0.0, eps_p = 0.0, eps_q = 0.0, p_star = 0.0, q_star = 0.0;
};

// Yield point = the first (rigid) peak of q* against eps_q (paper Sec. IV A
// 4: q* rises to a peak with almost no strain, then softens): the first row
// whose q* is at least that of every row before it and is not exceeded by any
// row up to window_eps_q of eps_q after it. A later, larger q* (a sample
// compacting after its collapse) is not the yield point; it is reported apart
// (max_*). The plastic strain increment at yield is taken over the window
// [peak, peak + window_eps_q] (rigid-plastic: the strains at yield are
// plastic); psi = asin(-d eps_p / d eps_q) (dilation positive).
struct YieldPoint {
  bool found = false;
  double q_star = 0.0, p_star = 0.0, eps_q = 0.0, eps_p = 0.0, gamma = 0.0;
  double d_eps_p = 0.0, d_eps_q = 0.0;  // plastic increment at yield
  double psi_deg = 0.0;                 // dilatancy angle, degrees (dilation positive)
  double max_q_star = 0.0, max_eps_q = 0.0, max_gamma = 0.0;  // the largest q* of the record, where
};
YieldPoint find_yield(const std::vector<ShearSample>& history, double window_eps_q = 0.005);

// The polar distribution of contact orientations (paper Fig. 8 insets) of the
// disk-disk contacts that World::contacts() lists: the angle of the normal,
// folded into [0, 180) degrees (n and -n are one orientation), counted in
// `sectors` equal sectors, bonded and unbonded apart; and the second-order
// fabric of each set, F = <n n^T>: anisotropy a = 2 (F_1 - F_2) (the
// distribution ~ (1 + a cos 2(theta - theta_a)) / pi; 0 isotropic, 2 all one
// orientation) and its major direction theta_a in [0, 180) degrees.
struct FabricPart {
  std::vector<int> counts;  // per sector, sector k = [k, k + 1) * 180 / sectors degrees
  int n = 0;
  double anisotropy = 0.0;      // dimensionless; 0 without contacts
  double direction_deg = 0.0;   // degrees from the x axis, counterclockwise
};
struct Fabric {
  int sectors = 0;
  FabricPart bonded, unbonded, all;
};
Fabric contact_fabric(const World& world, int sectors = 18);

// Mean of q*, p*, q*/p* over gamma >= gamma_from (steady state).
struct SteadyState {
  bool found = false;
  double q_star = 0.0, p_star = 0.0, ratio = 0.0;  // ratio = mean q* / mean p*
  double q_star_std = 0.0;                        // scatter of q*
  int samples = 0;
};
SteadyState steady_state(const std::vector<ShearSample>& history, double gamma_from);

}  // namespace cemcd
