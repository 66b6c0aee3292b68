// Optimal assignment (Hungarian / Kuhn-Munkres with potentials and shortest
// augmenting paths, O(n^2 m)) for a rectangular cost matrix, used to match
// loops between two surfaces. Ties between optimal assignments are broken
// deterministically towards the lowest indices.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace tailor::consistent {

/// Minimises the total cost of a one-to-one assignment of rows to columns of
/// an n x m matrix: min(n, m) pairs. Returns for each row its column, or -1
/// when the row is unassigned (only when n > m). The result is optimal up to
/// floating-point rounding of the sums (relative ~1e-12). Among optimal
/// assignments it returns the lexicographically smallest one along the shorter
/// side: for n <= m row 0 gets the lowest column it can have, then row 1, ...;
/// for n > m the same with the roles of rows and columns exchanged. An empty
/// matrix gives n entries -1.
/// \throw InvalidInput when a cost is NaN or infinite.
std::vector<int> optimal_assignment(const Eigen::MatrixXd& cost);

/// The total cost of an assignment as returned by optimal_assignment.
double assignment_cost(const Eigen::MatrixXd& cost, const std::vector<int>& column_of_row);

}  // namespace tailor::consistent
