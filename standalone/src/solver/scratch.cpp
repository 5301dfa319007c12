// SolverScratch: what the methods keep between steps (solver.hpp).
#include "admm.hpp"
#include "newton.hpp"
#include "solver.hpp"

namespace cemcd::detail {

SolverScratch::SolverScratch() = default;
SolverScratch::~SolverScratch() = default;

std::size_t SolverScratch::bytes() const {
  return drift.x.capacity() * sizeof(double) + drift.d_prev.capacity() * sizeof(double) +
         nlgs_at_check.capacity() * sizeof(SolverBody) +
         (newton ? newton->bytes() : 0) + (admm ? admm->bytes() : 0);
}

}  // namespace cemcd::detail
