#pragma once

#include <vector>

namespace tessera::tracking {

// The minimum-cost assignment of rows to columns (Kuhn-Munkres with potentials, O(n^2 m)) of a
// rows x cols cost matrix given row by row. Every row gets a column when rows <= cols, else every
// column a row. Returns per row its column, or -1. Pairs the caller must not make get a cost
// that no allowed total reaches (and are dropped afterwards by the caller's gate).
std::vector<int> SolveAssignment(const std::vector<double>& cost, int rows, int cols);

}  // namespace tessera::tracking
