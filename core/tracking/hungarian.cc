#include "core/tracking/hungarian.h"

#include <limits>
#include <stdexcept>

namespace tessera::tracking {
namespace {

// n <= m: rows 1..n to columns 1..m (1-based, as the potentials method is usually written).
std::vector<int> Solve(const std::vector<double>& a, int n, int m, bool transposed) {
  const double inf = std::numeric_limits<double>::infinity();
  auto cost = [&](int i, int j) {
    return transposed
               ? a[static_cast<size_t>(j - 1) * static_cast<size_t>(n) + static_cast<size_t>(i - 1)]
               : a[static_cast<size_t>(i - 1) * static_cast<size_t>(m) +
                   static_cast<size_t>(j - 1)];
  };
  std::vector<double> u(static_cast<size_t>(n) + 1, 0.0), v(static_cast<size_t>(m) + 1, 0.0);
  std::vector<int> p(static_cast<size_t>(m) + 1, 0), way(static_cast<size_t>(m) + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<size_t>(m) + 1, inf);
    std::vector<char> used(static_cast<size_t>(m) + 1, 0);
    do {
      used[static_cast<size_t>(j0)] = 1;
      const int i0 = p[static_cast<size_t>(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[static_cast<size_t>(j)]) continue;
        const double cur = cost(i0, j) - u[static_cast<size_t>(i0)] - v[static_cast<size_t>(j)];
        if (cur < minv[static_cast<size_t>(j)]) {
          minv[static_cast<size_t>(j)] = cur;
          way[static_cast<size_t>(j)] = j0;
        }
        if (minv[static_cast<size_t>(j)] < delta) {
          delta = minv[static_cast<size_t>(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[static_cast<size_t>(j)]) {
          u[static_cast<size_t>(p[static_cast<size_t>(j)])] += delta;
          v[static_cast<size_t>(j)] -= delta;
        } else {
          minv[static_cast<size_t>(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<size_t>(j0)];
      p[static_cast<size_t>(j0)] = p[static_cast<size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  // Row of each column -> column of each (original) row.
  std::vector<int> out(static_cast<size_t>(transposed ? m : n), -1);
  for (int j = 1; j <= m; ++j) {
    const int i = p[static_cast<size_t>(j)];
    if (i == 0) continue;
    if (transposed) {
      out[static_cast<size_t>(j - 1)] = i - 1;
    } else {
      out[static_cast<size_t>(i - 1)] = j - 1;
    }
  }
  return out;
}

}  // namespace

std::vector<int> SolveAssignment(const std::vector<double>& cost, int rows, int cols) {
  if (rows < 0 || cols < 0 || cost.size() != static_cast<size_t>(rows) * static_cast<size_t>(cols))
    throw std::invalid_argument("SolveAssignment: the cost matrix is not rows x cols");
  if (rows == 0 || cols == 0) return std::vector<int>(static_cast<size_t>(rows), -1);
  // The method assigns every row of a matrix with no more rows than columns: solve the transpose
  // when there are more rows (tracks) than columns (detections).
  if (rows <= cols) return Solve(cost, rows, cols, false);
  return Solve(cost, cols, rows, true);
}

}  // namespace tessera::tracking
