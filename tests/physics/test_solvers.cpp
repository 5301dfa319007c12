// The methods behind solver.method on small systems with known answers:
// each gives the exact static forces where they are determined, leaves the
// disks at rest, and the methods agree with each other within their error
// bounds (docs/solver.md). The proximal methods (newton, nlgs_proximal)
// solve the step's proximal problem, which at a steady load is the rigid one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cemcd/accuracy.hpp"
#include "helpers.hpp"

using namespace cemcd;
using namespace cemcd::test;

namespace {

const SolverMethod kMethods[] = {SolverMethod::Nlgs, SolverMethod::Newton, SolverMethod::ProximalNlgs,
                                 SolverMethod::Admm};

SolverSettings tight(SolverMethod method) {
  SolverSettings s = base_def().solver;
  s.method = method;
  s.velocity_tol = 1e-12;
  s.max_iter = 200000;
  s.check_every = 10;
  return s;
}

// Three disks stacked on the bottom wall under gravity.
WorldDef stack_def() {
  WorldDef def = base_def();
  def.gravity = {0.0, -9.81};
  def.bottom_wall = 0.0;
  const double r[3] = {0.006, 0.004, 0.005};
  double y = 0.0;
  for (double ri : r) {
    def.disks.push_back(disk(0.1, y + ri, ri));
    y += 2.0 * ri;
  }
  return def;
}

}  // namespace

TEST(Solvers, EveryMethodCarriesTheWeightOfAStack) {
  for (SolverMethod method : kMethods) {
    SCOPED_TRACE(std::string("solver.method = ") + method_name(method));
    WorldDef def = stack_def();
    def.solver = tight(method);
    World world(def);
    for (int k = 0; k < 20; ++k) {
      const StepReport r = world.step();
      EXPECT_TRUE(r.converged) << "step " << k << " solves " << r.solves << " residual " << r.residual_qm;
    }
    const double g = 9.81, rho = def.density;
    const double m[3] = {disk_mass(rho, 0.006), disk_mass(rho, 0.004), disk_mass(rho, 0.005)};
    const auto cs = world.contacts();
    const ContactView* wall = find_contact(cs, 0, kBottomWall);
    const ContactView* c01 = find_contact(cs, 0, 1);
    const ContactView* c12 = find_contact(cs, 1, 2);
    ASSERT_TRUE(wall && c01 && c12);
    const double w = (m[0] + m[1] + m[2]) * g;
    EXPECT_NEAR(wall->fn, w, 1e-9 * w);
    EXPECT_NEAR(c01->fn, (m[1] + m[2]) * g, 1e-9 * w);
    EXPECT_NEAR(c12->fn, m[2] * g, 1e-9 * w);
    for (const DiskView& d : world.disks()) {
      EXPECT_NEAR(d.vx, 0.0, 1e-12);
      EXPECT_NEAR(d.vy, 0.0, 1e-10);
    }
    EXPECT_NEAR(world.disks()[2].y, 2 * 0.006 + 2 * 0.004 + 0.005, 1e-10);
    EXPECT_LT(world.natural_map_residual().rms, 1e-9);
  }
}

TEST(Solvers, HyperstaticBondedColumnHoldsItsWeight) {
  // Two bonded disks between the bottom wall and a fixed top wall, under
  // gravity: the column's forces are fixed only up to a self-stress (any
  // compression, or tension below the bonds' threshold), but the difference
  // of the two wall forces is the weight, and nothing moves. This is the
  // system on which over-relaxation (solver.relax = 1.6) fails to converge.
  for (SolverMethod method : kMethods) {
    SCOPED_TRACE(std::string("solver.method = ") + method_name(method));
    WorldDef def = base_def();
    def.solver = tight(method);
    def.gravity = {0.0, -9.81};
    def.bottom_wall = 0.0;
    def.top_wall = 0.02;
    ContactLaw bonded;  // the paper's cemented law
    def.bonded_law = bonded;
    def.kinetics.creation = BondCreation::Touching;
    def.disks = {disk(0.1, 0.005, 0.005), disk(0.1, 0.015, 0.005)};
    World world(def);
    // Only the newton method must meet its own stopping rule here: sweeps
    // approach a hyperstatic system's solution set slowly along its
    // self-stress (docs/solver.md), while what the load determines is right.
    for (int k = 0; k < 20; ++k) {
      const bool converged = world.step().converged;
      if (method == SolverMethod::Newton) {
        EXPECT_TRUE(converged);
      }
    }
    const auto cs = world.contacts();
    const ContactView* bottom = find_contact(cs, 0, kBottomWall);
    const ContactView* top = find_contact(cs, 1, kTopWall);
    ASSERT_TRUE(bottom && top);
    const double weight = 2.0 * disk_mass(def.density, 0.005) * 9.81;
    EXPECT_NEAR(bottom->fn - top->fn, weight, 1e-9 * weight);
    for (const DiskView& d : world.disks()) {
      EXPECT_NEAR(d.vx, 0.0, 1e-12);
      EXPECT_NEAR(d.vy, 0.0, 1e-10);
    }
  }
}

TEST(Solvers, WedgedDiskEndsAtRestUnderASelfStress) {
  // A free disk between two fixed disks on a horizontal line, no gravity,
  // hits the right one at 0.01 m/s: the impact stops it, and the two normal
  // forces are then fixed only up to a self-stress (f_left = f_right >= 0,
  // test_warm_start.cpp). Each method must leave it at rest, with equal
  // normal forces and no friction.
  for (SolverMethod method : kMethods) {
    SCOPED_TRACE(std::string("solver.method = ") + method_name(method));
    WorldDef def = base_def();
    def.solver = tight(method);
    const double r = 0.005;
    DiskDef free = disk(0.1, 0.05, r);
    free.vx = 0.01;
    DiskDef right = disk(0.1 + 2.0 * r, 0.05, r), left = disk(0.1 - 2.0 * r, 0.05, r);
    right.fixed = left.fixed = true;
    def.disks = {free, right, left};
    World world(def);
    for (int k = 0; k < 10; ++k) {
      const bool converged = world.step().converged;  // as in the column above
      if (method == SolverMethod::Newton) {
        EXPECT_TRUE(converged);
      }
    }
    const auto cs = world.contacts();
    const ContactView* cr = find_contact(cs, 0, 1);
    const ContactView* cl = find_contact(cs, 0, 2);
    const double fr = cr ? cr->fn : 0.0, fl = cl ? cl->fn : 0.0;
    EXPECT_NEAR(fr, fl, 1e-9 * (1.0 + std::abs(fr)));
    if (cr) {
      EXPECT_NEAR(cr->ft, 0.0, 1e-12);
    }
    if (cl) {
      EXPECT_NEAR(cl->ft, 0.0, 1e-12);
    }
    EXPECT_NEAR(world.disks()[0].vx, 0.0, 1e-12);
    EXPECT_NEAR(world.disks()[0].vy, 0.0, 1e-12);
    EXPECT_NEAR(world.disks()[0].w, 0.0, 1e-9);
  }
}
