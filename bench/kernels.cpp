// Google Benchmark kernels of the solver's hot paths, on the benchmark's
// packing (cemcd/sample.hpp: lattice_packing, fully bonded, confined at
// sigma* = 0.1):
//   BM_Sweep        one NLGS sweep over all contacts (items: contact updates)
//   BM_Check        one convergence check (a pass of local solves, nothing applied)
//   BM_LocalSolve   the exact local solve of one non-sticking contact (contact_law.hpp)
//   BM_Detect       a neighbour-list rebuild (cell grid, periodic images)
//   build/bench/cemcd_bench [--benchmark_filter=Sweep] [--benchmark_format=json]
// `cemcd bench --disks N` times whole steps; these isolate the kernels.
#include <benchmark/benchmark.h>

#include <vector>

#include "cemcd/sample.hpp"
#include "cemcd/world.hpp"
#include "contact_law.hpp"
#include "detect.hpp"
#include "integrate.hpp"
#include "nlgs.hpp"

using namespace cemcd;

namespace {

// A confined packing of n disks with its contacts and this step's constraints.
struct Prepared {
  WorldState s;
  std::vector<detail::Constraint> cs;
};

Prepared prepared(long n) {
  World w(lattice_packing(n, 1));
  w.set_top_wall_stress(0.1 * 3000.0);
  w.step();
  Prepared p{w.state(), {}};
  detail::rebuild_contacts(p.s);
  detail::free_velocities(p.s);
  detail::prepare(p.s, p.cs);
  detail::warm_start(p.s, p.cs, p.s.disks.solver);
  return p;
}

void BM_Sweep(benchmark::State& state) {
  Prepared p = prepared(state.range(0));
  const detail::SolveLaws laws = detail::solve_laws(p.s);
  for (auto _ : state) detail::sweep(p.s.contacts, p.cs, p.s.disks.solver, laws);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(detail::count_active(p.cs)));
}
BENCHMARK(BM_Sweep)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_Check(benchmark::State& state) {
  Prepared p = prepared(state.range(0));
  const detail::SolveLaws laws = detail::solve_laws(p.s);
  for (auto _ : state) benchmark::DoNotOptimize(detail::check(p.s.contacts, p.cs, p.s.disks.solver, laws));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(detail::count_active(p.cs)));
}
BENCHMARK(BM_Check)->Arg(10000)->Unit(benchmark::kMicrosecond);

// A sliding contact between two disks: the stick trial fails, the case
// analysis runs (the expensive path of a cohesionless step's contacts).
void BM_LocalSolve(benchmark::State& state) {
  SolverBody A, B;
  A.imx = A.imy = B.imx = B.imy = 1.0 / 0.2;
  A.iI = B.iI = 2.0 / (0.2 * 0.005 * 0.005);
  A.r = B.r = 0.005;
  const detail::LocalW W = detail::delassus(A, B, 0.6, 0.8, A.r, B.r);
  const double q[3] = {-1e-3, 5e-3, 0.0};
  const bool rolling = state.range(0) != 0;
  for (auto _ : state) {
    double P[3] = {0.0, 0.0, 0.0};
    benchmark::DoNotOptimize(detail::solve_local_exact(W, q, 0.0, 0.3, rolling ? 0.0167 * 0.01 : 0.0, rolling, P));
    benchmark::DoNotOptimize(P);
  }
}
BENCHMARK(BM_LocalSolve)->Arg(0)->Arg(1);

void BM_Detect(benchmark::State& state) {
  Prepared p = prepared(state.range(0));
  for (auto _ : state) {
    detail::rebuild_contacts(p.s);
    benchmark::DoNotOptimize(p.s.contacts.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.s.disks.size()));
}
BENCHMARK(BM_Detect)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
