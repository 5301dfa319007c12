// The bodies' velocity system K = M + H^T D H that the factorizing methods
// (newton, admm) solve: M the bodies' masses, H the contacts' rows (n, t, r
// per contact, constraints.hpp), D >= 0 one weight per row (0: the row is
// out). K is symmetric positive definite whatever the contact network (M is
// in it), and sparse as the contact graph; Eigen's SimplicialLDLT with AMD
// ordering factorizes it, the pattern analysed once per contact list.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "cemcd/state.hpp"
#include "../constraints.hpp"

namespace cemcd::detail {

// The three rows (n, t, r) of H for one contact over its 6 local slots
// (a: vx, vy, w; b: vx, vy, w).
struct Rows {
  double h[3][6];
};
struct VelocitySystem {
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  // The pattern (rebuilt when the contacts' bodies change): degrees of
  // freedom per solver body, the lower triangle of K, and where each
  // contact's 6 x 6 block lands in K's values.
  std::vector<std::int32_t> first_dof;  // per solver body; -1: none
  std::vector<std::uint8_t> n_dof;      // per solver body: 0, 1 (top wall: y), 3 (disk)
  std::vector<double> dof_mass;         // per dof: m, m, I or the wall's mass, kg, kg, kg m^2
  int dofs = 0;
  std::vector<std::int64_t> pairs;      // per contact: (a, b) at the analysis, -1 outside the solve
  std::vector<std::int32_t> slot;       // per contact: 21 value indices (local upper triangle), -1: none
  std::vector<std::int32_t> diag_slot;  // per dof
  // This step's rows and their dofs, per contact (velocity_system_begin).
  std::vector<Rows> rows;
  std::vector<std::array<int, 6>> dof_of;
  Matrix K;
  Eigen::SimplicialLDLT<Matrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  bool analyzed = false;
  bool factorized = false;

  std::size_t bytes() const;
};

Rows rows_of(const Constraint& c, const SolverBody& A, const SolverBody& B);

// Global dof of each local slot of contact c (-1: none).
void slot_dofs(const VelocitySystem& m, const Constraint& c, int g[6]);

// Dofs, pattern, masses and rows for this step's constraints (the symbolic
// factorization is redone only when the contact list or the dofs change).
void velocity_system_begin(VelocitySystem& m, const std::vector<Constraint>& cs,
                           const std::vector<SolverBody>& bodies, std::size_t n_disks);

// K = M + sum_j D_j h_j h_j^T (D: 3 per contact), factorized; false if it failed.
bool velocity_system_factorize(VelocitySystem& m, const std::vector<Constraint>& cs, const std::vector<double>& D);

// rhs = sum_j h_j f_j over the rows (f: 3 per contact; rows with f_j = 0 add nothing).
void add_rows_transposed(const VelocitySystem& m, const std::vector<Constraint>& cs, const std::vector<double>& f,
                         std::vector<double>& rhs);

// out_j = h_j . dv per row (3 per contact; 0 outside the solve).
void rows_times(const VelocitySystem& m, const std::vector<Constraint>& cs, const std::vector<double>& dv,
                std::vector<double>& out);

}  // namespace cemcd::detail
