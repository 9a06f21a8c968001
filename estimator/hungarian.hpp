#pragma once
/// Optimal assignment (the Hungarian method, O(n^3)) for rectangular cost matrices.

#include <Eigen/Core>
#include <vector>

namespace mrio {

/// Assigns rows to columns minimising the total cost. For an r x c matrix, min(r, c) pairs are made;
/// result[i] is the column of row i, or -1 when row i is left out (more rows than columns). Empty inputs
/// give an empty (or all -1) result. Costs must be finite.
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost);

/// Convenience: maximise a score matrix (e.g. similarities) instead.
std::vector<int> solve_assignment_max(const Eigen::MatrixXd& score);

}  // namespace mrio
