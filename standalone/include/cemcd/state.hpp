// The complete state of a world as plain data: what a checkpoint saves and a
// resume restores, byte for byte. Nothing here is derived scratch (neighbour
// grids, solver constraints): those are rebuilt from this.
#pragma once

#include <cstdint>
#include <vector>

#include "cemcd/types.hpp"

namespace cemcd {

// What the NLGS touches of a body: velocity and inverse mass. Disks are
// isotropic (imx = imy = 1/m); the top wall is not (imx = 0 while it is driven
// horizontally, imy = 1/M_wall while it is stress-controlled).
struct SolverBody {
  double vx = 0.0, vy = 0.0;    // m/s
  double w = 0.0;               // rad/s
  double imx = 0.0, imy = 0.0;  // inverse mass per axis, m/kg
  double iI = 0.0;              // inverse moment of inertia, 1/(kg m)
  double r = 0.0;               // lever arm of its contacts: the disk's radius (0 for a wall), m
};

// Disk flags.
enum DiskFlag : std::uint8_t {
  kFixed = 1,           // never moves
  kOnBottomWall = 2,    // moves rigidly with the bottom wall (shear phase)
  kOnTopWall = 4,       // moves rigidly with the top wall (shear phase)
};

struct ExternalLoad {
  std::int32_t body = 0;  // internal disk index
  double fx = 0.0, fy = 0.0;  // N/m
  double torque = 0.0;        // N
};

// Disks, in internal (cell) order; id[k] is the case-file id of disk k.
// solver has n_disks() + 2 entries: the disks, then the bottom and the top wall.
struct Disks {
  std::vector<std::int32_t> id;
  std::vector<double> x, y, theta, r;  // m, m, rad, m
  std::vector<std::uint8_t> flags;     // DiskFlag bits
  std::vector<SolverBody> solver;
  std::vector<ExternalLoad> loads;     // sparse: only disks that have one
  std::size_t size() const { return id.size(); }
};

enum class WallMode : std::uint8_t {
  Fixed,   // does not move vertically
  Stress,  // vertical motion free under a constant imposed force (stress-controlled)
};

struct Wall {
  bool present = false;
  double y = 0.0;               // m
  double x_shift = 0.0;         // cumulative horizontal displacement, m
  WallMode mode = WallMode::Fixed;
  double sigma = 0.0;           // imposed stress, Pa (compression positive: pushes towards the disks)
  double mass = 0.0;            // kg/m, used when mode == Stress
};

// One persistent contact (a neighbour pair within the detection margin).
// Invariant: i < j for disk pairs; j < 0 for a wall. 64 bytes, one cache
// line, no padding; what the NLGS derives from it for one step (normal,
// bias, inverse block, solver bodies) is scratch beside it, rebuilt every
// step (src/constraints.hpp), so a checkpoint saves only this.
struct alignas(64) Contact {
  std::int32_t i = 0;      // internal disk index
  std::int32_t j = 0;      // internal disk index, or kBottomWall / kTopWall
  std::int16_t shift = 0;  // periodic image of j: x_j + shift * width (|shift| <= 32767, checked)
  std::uint8_t bonded = 0; // 1: intact cemented bond
  std::uint8_t anchor = 0; // bond zone fixed to 0: i, 1: j (flips when bodies are renumbered)
  // Creep of an intact bond while it sticks (numerical, from the NLGS
  // tolerance): the gap it holds, and the tangential slip and relative
  // rotation accumulated since it last moved at a threshold. The next step
  // steers them back (a rigid bond does not creep); a component that moved at
  // its threshold (opening at f_a, sliding, rolling) is reset, so plastic
  // motion stays and counts towards Omega.
  float gap0 = 0.0f;                // m
  // Accumulated impulses of the last step: normal (compression positive),
  // tangential (on j along t = perp(n)), rolling (couple on i; -couple on j).
  // The NLGS accumulates them here directly (no copy in the solver scratch).
  double impulse[3] = {0.0, 0.0, 0.0};  // N s/m, N s/m, N s
  // Bond (paper Fig. 6b), with A the anchor and B the other body: the
  // material point of B at the contact when the bond formed, in B's body
  // frame, and where it was then in A's body frame. The bond breaks once that
  // point is more than Omega from there, in A's frame. A wall's frame
  // translates with it (x_shift, y).
  // Single precision is ample: Omega l ~ 5e-5 m against a resolution of
  // ~5e-10 m at a radius of 5e-3 m.
  float point_b[2] = {0.0f, 0.0f};  // m
  float ref_a[2] = {0.0f, 0.0f};    // m
  // With BondRupture::Plastic (types.hpp) nothing of the slip and rotation is
  // steered back, and these two hold instead how far the rupture zone has
  // moved with the sticking bond: x, y in A's frame, m (bonds.cpp).
  float creep_t = 0.0f;             // m   (see gap0; plastic: zone shift x, m)
  float creep_r = 0.0f;             // rad (see gap0; plastic: zone shift y, m)
};
static_assert(sizeof(Contact) == 64, "Contact: one cache line");

struct Counters {
  std::int64_t step = 0;            // steps done
  double time = 0.0;                // s
  double drift = 0.0;               // bound on relative displacement since the last neighbour rebuild, m
  std::int64_t rebuilds = 0;        // neighbour-list rebuilds
  std::int64_t bonds_formed = 0;
  std::int64_t bonds_broken = 0;
  std::int64_t unconverged_steps = 0;  // steps that reached max_iter
  std::int64_t next_reorder = 0;       // rebuild count at which bodies are next sorted into cell order
};

// What a bond was doing in the step it left Omega (paper Sec. II B 3), read
// off that step's impulses against its thresholds: opening at the tensile
// threshold f_a, sliding at the Coulomb bound, rolling at the rolling bound,
// sliding and rolling both, or none of them (it left Omega below every
// threshold: the creep the solve's tolerance leaves, or both sides driven).
enum class BreakCause : std::uint8_t { Tension = 0, Sliding = 1, Rolling = 2, Mixed = 3, Stuck = 4 };
inline constexpr int kBreakCauses = 5;

// One rupture of the last step: where and how (16 + 8 + 8 bytes, no padding).
struct BondBreak {
  double x = 0.0, y = 0.0;      // contact point at the rupture (middle of the gap, x unwrapped), m
  float nx = 0.0f, ny = 0.0f;   // unit normal i -> j
  BreakCause cause = BreakCause::Stuck;
  std::uint8_t reserved[7] = {0, 0, 0, 0, 0, 0, 0};
};
static_assert(sizeof(BondBreak) == 32, "BondBreak: no padding");

struct WorldState {
  Vec2 gravity{0.0, 0.0};
  double density = 2600.0;
  bool periodic = false;
  double width = 0.0;  // periodic width, m (0 if not periodic)
  Wall bottom, top;
  ContactLaw bonded_law, unbonded_law;
  BondKinetics kinetics;
  StepSettings step;
  BondSettings bond;
  SolverSettings solver;
  Disks disks;
  std::vector<Contact> contacts;  // sorted by (i, j, shift)
  Counters counters;
  // The bonds the last step broke (break_bonds fills it anew each step): a
  // run reads it after the step to count the ruptures by cause and place.
  std::vector<BondBreak> last_breaks;
};

// The state's settings as the registry reads them (solver_settings.hpp).
inline Settings settings_of(const WorldState& s) { return {s.step, s.bond, s.solver}; }

}  // namespace cemcd
