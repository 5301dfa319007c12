// The solvers of a step's contact problem behind one interface, chosen by
// solver.method (docs/solver.md). Every method solves the same problem, the
// one the NLGS's local solve defines contact by contact (contact_law.hpp),
// starting from the same warm-started iterate; they differ only in the path
// to its solution and in their stopping rule.
//
// On entry the impulses are in WorldState::contacts (warm start), the
// velocities in WorldState::disks.solver are the free velocities plus the
// warm start's, and `free_bodies` holds the free velocities alone. On exit
// the impulses and velocities are the solution the method accepted, and
// v = v_free + M^-1 H^T P holds.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "cemcd/accuracy.hpp"
#include "cemcd/state.hpp"
#include "cemcd/world.hpp"
#include "../constraints.hpp"
#include "../extrapolate.hpp"
#include "../passes.hpp"
#include "proximal.hpp"

namespace cemcd::detail {

struct NewtonScratch;  // solver/newton.cpp: the sparse factorization kept between steps
struct AdmmScratch;    // solver/admm.cpp: the same for admm

// What a method keeps between steps (scratch: never saved; a resumed run
// rebuilds it, so it must not change the bits of a step: see each method).
struct SolverScratch {
  SolverScratch();
  ~SolverScratch();
  DriftState drift;                          // nlgs with solver.extrapolate > 0
  std::vector<SolverBody> nlgs_at_check;     // nlgs: the velocities at its last convergence check
  ProximalProblem proximal;                  // newton, nlgs_proximal: this step's proximal problem
  std::unique_ptr<NewtonScratch> newton;     // newton
  std::unique_ptr<AdmmScratch> admm;         // admm
  std::size_t bytes() const;
};

struct SolveInput {
  WorldState& s;
  std::vector<Constraint>& cs;
  const Passes& passes;
  const std::vector<SolverBody>& free_bodies;
  std::size_t n_active = 0;  // contacts in the solve
  SolverScratch& scratch;
  const std::function<void(const SolveProgress&)>* observer = nullptr;  // benchmarks only

  void observe(const SolveProgress& p) const {
    if (observer != nullptr && *observer) (*observer)(p);
  }
  // v = v_free + M^-1 H^T P from the impulses in the contacts.
  void rebuild_velocities() const {
    s.disks.solver = free_bodies;
    passes.warm_start();
  }
};

StepReport solve_nlgs(const SolveInput& in);
StepReport solve_newton(const SolveInput& in);
StepReport solve_proximal_nlgs(const SolveInput& in);
StepReport solve_admm(const SolveInput& in);

// The report's status counts from the final impulses and their cones (newton, admm).
void count_statuses(const SolveInput& in, StepReport& rep);

inline StepReport solve(const SolveInput& in) {
  switch (in.s.solver.method) {
    case SolverMethod::Newton: return solve_newton(in);
    case SolverMethod::ProximalNlgs: return solve_proximal_nlgs(in);
    case SolverMethod::Admm: return solve_admm(in);
    case SolverMethod::Nlgs: break;
  }
  return solve_nlgs(in);
}

// Status counts and residual norms of the NLGS convergence check into a report.
void record_check(const Residual& r, StepReport& rep);

// The scale a velocity change is measured against (its relative size is the
// methods' error estimate): the larger of |v|_M and |v - v_free|_M, so that a
// body at rest under a load (v ~ 0) is measured against what its contacts do.
double velocity_scale2(const std::vector<SolverBody>& v, const std::vector<SolverBody>& v_free);

// |a - b|_M^2 over the bodies of a that can move (cemcd/accuracy.hpp: velocity_norm2).
double velocity_difference_norm2(const std::vector<SolverBody>& a, const std::vector<SolverBody>& b);

}  // namespace cemcd::detail
