// The measures of cemcd/accuracy.hpp.
#include "cemcd/accuracy.hpp"

#include <cmath>

#include "../impl.hpp"
#include "../nlgs.hpp"
#include "solver.hpp"

namespace cemcd {

double relative_velocity_error(const std::vector<SolverBody>& a, const std::vector<SolverBody>& ref) {
  const double n2 = velocity_norm2(ref);
  const double d2 = detail::velocity_difference_norm2(ref, a);
  return n2 > 0.0 ? std::sqrt(d2 / n2) : std::sqrt(d2);
}

NaturalMapResidual World::natural_map_residual() const {
  const Impl& m = *impl_;
  const bool proximal = m.s.solver.method != SolverMethod::Nlgs;
  return detail::natural_map(proximal ? &m.solver.proximal : nullptr, m.s.contacts, m.constraints, m.s.disks.solver,
                             detail::solve_laws(m.s));
}

}  // namespace cemcd
