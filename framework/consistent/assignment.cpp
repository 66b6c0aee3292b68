// Optimal assignment (see assignment.h).
//
// The solver adds rows one at a time and grows a shortest augmenting path
// from each (Dijkstra on reduced costs with row and column potentials u, v),
// so that u_i + v_j <= c_ij always holds, with equality on matched pairs, and
// v_j < 0 only for matched columns. By complementary slackness an assignment
// is optimal iff it uses only tight pairs (c_ij = u_i + v_j) and covers every
// column with v_j < 0 ("required" columns).
//
// Ties: optimal assignments are the perfect matchings of the tight graph once
// m - n dummy rows, adjacent to every non-required column, fill the free
// columns. The lexicographically smallest one is found row by row: row i may
// move from its column j0 to a column j iff j0 can be reached from j along an
// alternating chain (j's occupant moves on, ..., someone moves into j0). One
// backward search from j0 per row finds every such j, so the pass costs
// O(n^2 m) like the solver. Tightness is tested with a tolerance of a few
// ulps of the largest cost; the pass keeps the solver's assignment if the
// tie-broken one is more expensive beyond rounding.
#include "framework/consistent/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "framework/core/error.h"

namespace tailor::consistent {
namespace {

struct Solution {
  std::vector<int> col_of_row;  // n entries
  std::vector<double> u, v;     // potentials (0-based)
};

// Shortest augmenting paths; n <= m.
Solution hungarian(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based arrays; index 0 of the columns is the virtual start.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), minv(m + 1);
  std::vector<int> row_of_col(m + 1, 0), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (int i = 1; i <= n; ++i) {
    row_of_col[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = row_of_col[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = c(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {  // strict: the lowest column among equals
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of_col[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of_col[j0] != 0);
    do {
      const int j1 = way[j0];
      row_of_col[j0] = row_of_col[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  Solution s;
  s.col_of_row.assign(n, -1);
  for (int j = 1; j <= m; ++j)
    if (row_of_col[j] != 0) s.col_of_row[row_of_col[j] - 1] = j - 1;
  s.u.assign(u.begin() + 1, u.end());
  s.v.assign(v.begin() + 1, v.end());
  return s;
}

// The lexicographically smallest optimal assignment (see the file comment); n <= m.
std::vector<int> smallest_optimal(const Eigen::MatrixXd& c, const Solution& s, double tol) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  auto tight = [&](int i, int j) { return c(i, j) - s.u[i] - s.v[j] <= tol; };
  std::vector<char> required(m);
  for (int j = 0; j < m; ++j) required[j] = s.v[j] < -tol;

  std::vector<int> col_of_row = s.col_of_row, row_of_col(m, -1);
  auto rebuild_row_of_col = [&] {
    std::fill(row_of_col.begin(), row_of_col.end(), -1);
    for (int i = 0; i < n; ++i) row_of_col[col_of_row[i]] = i;
  };
  rebuild_row_of_col();

  std::vector<char> fixed(n, 0), row_reached(n);
  std::vector<int> via(m), queue;
  queue.reserve(m);
  for (int i = 0; i < n; ++i) {
    const int j0 = col_of_row[i];
    // Backward search: via[c] = the column the occupant of c moves to so
    // that the chain ends in j0 (kRoot for j0; -2 = not reached).
    constexpr int kUnreached = -2, kRoot = -1;
    std::fill(via.begin(), via.end(), kUnreached);
    std::fill(row_reached.begin(), row_reached.end(), 0);
    bool dummies_used = false;
    via[j0] = kRoot;
    queue.assign(1, j0);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int col = queue[q];
      for (int r = 0; r < n; ++r) {
        if (r == i || fixed[r] || row_reached[r] || !tight(r, col)) continue;
        row_reached[r] = 1;
        const int from = col_of_row[r];
        if (via[from] == kUnreached) {
          via[from] = col;
          queue.push_back(from);
        }
      }
      if (!required[col] && !dummies_used) {
        // A dummy row may move into col: every free column can be vacated.
        dummies_used = true;
        for (int f = 0; f < m; ++f) {
          if (row_of_col[f] == -1 && via[f] == kUnreached) {
            via[f] = col;
            queue.push_back(f);
          }
        }
      }
    }
    int best = j0;
    for (int j = 0; j < j0; ++j) {
      if (via[j] != kUnreached && tight(i, j)) {
        best = j;
        break;
      }
    }
    if (best != j0) {
      // Shift along the chain: i takes best, each occupant moves to via[].
      std::vector<std::pair<int, int>> moves = {{i, best}};
      for (int col = best; col != j0; col = via[col]) {
        const int occupant = row_of_col[col];
        if (occupant >= 0) moves.emplace_back(occupant, via[col]);
      }
      for (const auto& [r, col] : moves) col_of_row[r] = col;
      rebuild_row_of_col();
    }
    fixed[i] = 1;
  }
  return col_of_row;
}

std::vector<int> solve_wide(const Eigen::MatrixXd& c) {
  const Solution s = hungarian(c);
  const double max_abs = c.size() == 0 ? 0.0 : c.cwiseAbs().maxCoeff();
  const double eps = std::numeric_limits<double>::epsilon();
  const double n_plus_m = static_cast<double>(c.rows() + c.cols());
  const double tol = 16.0 * eps * n_plus_m * max_abs;
  std::vector<int> tied = smallest_optimal(c, s, tol);
  const double slack = 4.0 * eps * n_plus_m * max_abs;
  if (assignment_cost(c, tied) > assignment_cost(c, s.col_of_row) + slack) return s.col_of_row;
  return tied;
}

}  // namespace

double assignment_cost(const Eigen::MatrixXd& cost, const std::vector<int>& column_of_row) {
  double total = 0;
  for (std::size_t i = 0; i < column_of_row.size(); ++i)
    if (column_of_row[i] >= 0) total += cost(static_cast<Eigen::Index>(i), column_of_row[i]);
  return total;
}

std::vector<int> optimal_assignment(const Eigen::MatrixXd& cost) {
  const Eigen::Index n = cost.rows(), m = cost.cols();
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (!std::isfinite(cost(i, j)))
        throw InvalidInput(fmt::format("assignment cost ({}, {}) is not finite", i, j));
  if (n == 0 || m == 0) return std::vector<int>(n, -1);
  if (n <= m) return solve_wide(cost);
  const std::vector<int> row_of_col = solve_wide(cost.transpose());
  std::vector<int> col_of_row(n, -1);
  for (Eigen::Index j = 0; j < m; ++j) col_of_row[row_of_col[j]] = static_cast<int>(j);
  return col_of_row;
}

}  // namespace tailor::consistent
