#include "integrate.hpp"

#include <algorithm>
#include <cmath>

namespace cemcd::detail {

void update_inverse_masses(WorldState& s) {
  Disks& d = s.disks;
  const std::size_t n = d.size();
  d.solver.resize(n + 2);
  for (std::size_t k = 0; k < n; ++k) {
    SolverBody& b = d.solver[k];
    b.r = d.r[k];
    if (d.flags[k] & (kFixed | kOnBottomWall | kOnTopWall)) {
      b.imx = b.imy = b.iI = 0.0;
      if (d.flags[k] & kFixed) b.vx = b.vy = b.w = 0.0;
      continue;
    }
    const double m = s.density * M_PI * d.r[k] * d.r[k];
    b.imx = b.imy = 1.0 / m;
    b.iI = 2.0 / (m * d.r[k] * d.r[k]);  // I = m r^2 / 2
  }
  SolverBody& bottom = d.solver[n];
  bottom = SolverBody{};  // immovable, lever arm 0
  SolverBody& top = d.solver[n + 1];
  top.imx = 0.0;  // horizontal motion imposed
  top.iI = 0.0;
  top.r = 0.0;
  top.imy = (s.top.present && s.top.mode == WallMode::Stress && s.top.mass > 0.0) ? 1.0 / s.top.mass : 0.0;
}

void free_velocities(WorldState& s) {
  Disks& d = s.disks;
  const std::size_t n = d.size();
  const double dt = s.step.dt;
  const double gx = dt * s.gravity.x, gy = dt * s.gravity.y;
  for (std::size_t k = 0; k < n; ++k) {
    if (d.flags[k] & (kFixed | kOnBottomWall | kOnTopWall)) continue;
    d.solver[k].vx += gx;
    d.solver[k].vy += gy;
  }
  for (const ExternalLoad& L : d.loads) {
    SolverBody& b = d.solver[L.body];
    b.vx += dt * L.fx * b.imx;
    b.vy += dt * L.fy * b.imy;
    b.w += dt * L.torque * b.iI;
  }
  SolverBody& top = d.solver[n + 1];
  if (s.top.present && s.top.mode == WallMode::Stress && top.imy > 0.0) {
    // sigma > 0 compresses: a force sigma * width pushing the wall down.
    top.vy += -dt * s.top.sigma * s.width * top.imy;
  } else {
    top.vy = 0.0;
  }
  d.solver[n] = SolverBody{};
}

double update_positions(WorldState& s) {
  Disks& d = s.disks;
  const std::size_t n = d.size();
  const double dt = s.step.dt;
  const SolverBody& bottom = d.solver[n];
  const SolverBody& top = d.solver[n + 1];
  double vmax2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint8_t f = d.flags[k];
    if (f & kFixed) continue;
    const SolverBody& b = (f & kOnBottomWall) ? bottom : (f & kOnTopWall) ? top : d.solver[k];
    d.x[k] += dt * b.vx;
    d.y[k] += dt * b.vy;
    d.theta[k] += dt * b.w;
    vmax2 = std::max(vmax2, b.vx * b.vx + b.vy * b.vy);
  }
  if (s.top.present) {
    s.top.y += dt * top.vy;
    s.top.x_shift += dt * top.vx;
  }
  return std::sqrt(vmax2);
}

}  // namespace cemcd::detail
