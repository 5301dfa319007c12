// The bodies' velocity system (velocity_system.hpp).
#include "velocity_system.hpp"

#include <algorithm>

namespace cemcd::detail {
namespace {

// The degrees of freedom of the solver bodies; true if they differ from the system's.
bool update_dofs(VelocitySystem& m, const std::vector<SolverBody>& bodies, std::size_t n_disks) {
  bool changed = m.first_dof.size() != bodies.size();
  m.first_dof.resize(bodies.size());
  m.n_dof.resize(bodies.size());
  int next = 0;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const SolverBody& b = bodies[k];
    const int n = k < n_disks ? (b.imx > 0.0 ? 3 : 0) : (b.imy > 0.0 ? 1 : 0);  // walls: the top one's y
    const std::int32_t first = n > 0 ? next : -1;
    changed = changed || m.first_dof[k] != first || m.n_dof[k] != n;
    m.first_dof[k] = first;
    m.n_dof[k] = static_cast<std::uint8_t>(n);
    next += n;
  }
  changed = changed || m.dofs != next;
  m.dofs = next;
  return changed;
}

std::int64_t pair_key(const Constraint& c) {
  return c.a < 0 ? -1 : (static_cast<std::int64_t>(c.a) << 32) | static_cast<std::uint32_t>(c.b);
}

// The index of K's stored entry (row, col), row >= col.
std::int32_t value_index(const VelocitySystem::Matrix& K, int row, int col) {
  const int* inner = K.innerIndexPtr();
  const int* b = inner + K.outerIndexPtr()[col];
  const int* e = inner + K.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(b, e, row);
  return (it != e && *it == row) ? static_cast<std::int32_t>(it - inner) : -1;
}

// Pattern and symbolic factorization: every contact in the solve couples its
// bodies' dofs, whatever its rows' weights (which only change values).
void analyze(VelocitySystem& m, const std::vector<Constraint>& cs) {
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(static_cast<std::size_t>(m.dofs) + 21 * cs.size());
  for (int d = 0; d < m.dofs; ++d) t.emplace_back(d, d, 1.0);
  m.pairs.resize(cs.size());
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Constraint& c = cs[k];
    m.pairs[k] = pair_key(c);
    if (c.a < 0) continue;
    int g[6];
    slot_dofs(m, c, g);
    for (int p = 0; p < 6; ++p)
      for (int q = p; q < 6; ++q)
        if (g[p] >= 0 && g[q] >= 0) t.emplace_back(std::max(g[p], g[q]), std::min(g[p], g[q]), 1.0);
  }
  m.K.resize(m.dofs, m.dofs);
  m.K.setFromTriplets(t.begin(), t.end());
  m.K.makeCompressed();
  m.slot.assign(21 * cs.size(), -1);
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Constraint& c = cs[k];
    if (c.a < 0) continue;
    int g[6];
    slot_dofs(m, c, g);
    int s = 0;
    for (int p = 0; p < 6; ++p)
      for (int q = p; q < 6; ++q, ++s)
        if (g[p] >= 0 && g[q] >= 0) m.slot[21 * k + s] = value_index(m.K, std::max(g[p], g[q]), std::min(g[p], g[q]));
  }
  m.diag_slot.resize(m.dofs);
  for (int d = 0; d < m.dofs; ++d) m.diag_slot[d] = value_index(m.K, d, d);
  m.ldlt.analyzePattern(m.K);
  m.analyzed = true;
  m.factorized = false;
}

void dof_masses(VelocitySystem& m, const std::vector<SolverBody>& bodies) {
  m.dof_mass.assign(m.dofs, 0.0);
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const std::int32_t f = m.first_dof[k];
    if (f < 0) continue;
    const SolverBody& b = bodies[k];
    if (m.n_dof[k] == 3) {
      m.dof_mass[f] = 1.0 / b.imx;
      m.dof_mass[f + 1] = 1.0 / b.imy;
      m.dof_mass[f + 2] = 1.0 / b.iI;
    } else {
      m.dof_mass[f] = 1.0 / b.imy;
    }
  }
}

}  // namespace

std::size_t VelocitySystem::bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  // K and its factor: values and indices (Eigen keeps no capacity beyond them).
  const std::size_t k_bytes = static_cast<std::size_t>(K.nonZeros()) * (sizeof(double) + sizeof(int));
  return b(first_dof) + b(n_dof) + b(dof_mass) + b(pairs) + b(slot) + b(diag_slot) + b(rows) + b(dof_of) +
         3 * k_bytes;
}

Rows rows_of(const Constraint& c, const SolverBody& A, const SolverBody& B) {
  const double nx = c.nx, ny = c.ny;
  return {{{-nx, -ny, 0.0, nx, ny, 0.0},
           {ny, -nx, -A.r, -ny, nx, -B.r},
           {0.0, 0.0, 1.0, 0.0, 0.0, -1.0}}};
}

void slot_dofs(const VelocitySystem& m, const Constraint& c, int g[6]) {
  const std::int32_t body[2] = {c.a, c.b};
  for (int side = 0; side < 2; ++side) {
    const std::int32_t first = m.first_dof[body[side]];
    const int n = m.n_dof[body[side]];
    for (int q = 0; q < 3; ++q) g[3 * side + q] = -1;
    if (n == 3) {
      for (int q = 0; q < 3; ++q) g[3 * side + q] = first + q;
    } else if (n == 1) {
      g[3 * side + 1] = first;  // a wall moves along y only
    }
  }
}

void velocity_system_begin(VelocitySystem& m, const std::vector<Constraint>& cs,
                           const std::vector<SolverBody>& bodies, std::size_t n_disks) {
  bool repattern = update_dofs(m, bodies, n_disks) || !m.analyzed || m.pairs.size() != cs.size();
  for (std::size_t k = 0; !repattern && k < cs.size(); ++k) repattern = m.pairs[k] != pair_key(cs[k]);
  if (repattern) analyze(m, cs);
  dof_masses(m, bodies);
  m.rows.resize(cs.size());
  m.dof_of.resize(cs.size());
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Constraint& c = cs[k];
    if (c.a < 0) continue;
    m.rows[k] = rows_of(c, bodies[c.a], bodies[c.b]);
    slot_dofs(m, c, m.dof_of[k].data());
  }
  m.factorized = false;
}

bool velocity_system_factorize(VelocitySystem& m, const std::vector<Constraint>& cs, const std::vector<double>& D) {
  double* val = m.K.valuePtr();
  std::fill(val, val + m.K.nonZeros(), 0.0);
  for (int d = 0; d < m.dofs; ++d) val[m.diag_slot[d]] += m.dof_mass[d];
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Constraint& c = cs[k];
    if (c.a < 0) continue;
    const Rows& R = m.rows[k];
    const std::int32_t* slot = &m.slot[21 * k];
    for (int j = 0; j < 3; ++j) {
      const double w = D[3 * k + j];
      if (w == 0.0) continue;
      const double* h = R.h[j];
      int s = 0;
      for (int p = 0; p < 6; ++p)
        for (int q = p; q < 6; ++q, ++s)
          if (slot[s] >= 0) val[slot[s]] += w * h[p] * h[q];
    }
  }
  m.ldlt.factorize(m.K);
  m.factorized = m.ldlt.info() == Eigen::Success;
  return m.factorized;
}

void add_rows_transposed(const VelocitySystem& m, const std::vector<Constraint>& cs, const std::vector<double>& f,
                         std::vector<double>& rhs) {
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Constraint& c = cs[k];
    if (c.a < 0) continue;
    const Rows& R = m.rows[k];
    const int* g = m.dof_of[k].data();
    for (int j = 0; j < 3; ++j) {
      const double fj = f[3 * k + j];
      if (fj == 0.0) continue;
      for (int p = 0; p < 6; ++p)
        if (g[p] >= 0) rhs[g[p]] += R.h[j][p] * fj;
    }
  }
}

void rows_times(const VelocitySystem& m, const std::vector<Constraint>& cs, const std::vector<double>& dv,
                std::vector<double>& out) {
  out.assign(3 * cs.size(), 0.0);
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Constraint& c = cs[k];
    if (c.a < 0) continue;
    const Rows& R = m.rows[k];
    const int* g = m.dof_of[k].data();
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int p = 0; p < 6; ++p)
        if (g[p] >= 0) s += R.h[j][p] * dv[g[p]];
      out[3 * k + j] = s;
    }
  }
}

}  // namespace cemcd::detail
