#include "estimator/hungarian.hpp"

#include <cmath>
#include <limits>

#include "estimator/error.hpp"

namespace mrio {

std::vector<int> solve_assignment(const Eigen::MatrixXd& cost_in) {
  const int rows = static_cast<int>(cost_in.rows()), cols = static_cast<int>(cost_in.cols());
  std::vector<int> result(static_cast<std::size_t>(rows), -1);
  if (rows == 0 || cols == 0) return result;
  if (!cost_in.allFinite()) throw Error("solve_assignment: cost matrix has non-finite entries");
  // The shortest-augmenting-path form of the Hungarian method (Kuhn-Munkres with row and column
  // potentials) needs n <= m: transpose when there are more rows than columns.
  const bool transposed = rows > cols;
  // Row-major: the inner loop below runs along a row.
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const RowMajor cost = transposed ? RowMajor(cost_in.transpose()) : RowMajor(cost_in);
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based arrays; column 0 is the virtual start of each augmenting path.
  std::vector<double> u(static_cast<std::size_t>(n + 1), 0.0), v(static_cast<std::size_t>(m + 1), 0.0);
  std::vector<int> p(static_cast<std::size_t>(m + 1), 0), way(static_cast<std::size_t>(m + 1), 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<std::size_t>(m + 1), inf);
    std::vector<char> used(static_cast<std::size_t>(m + 1), 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = inf;
      int j1 = 0;
      const double* row = cost.data() + static_cast<std::ptrdiff_t>(i0 - 1) * m;
      for (int j = 1; j <= m; ++j) {
        if (used[static_cast<std::size_t>(j)]) continue;
        const double cur = row[j - 1] - u[static_cast<std::size_t>(i0)] - v[static_cast<std::size_t>(j)];
        if (cur < minv[static_cast<std::size_t>(j)]) {
          minv[static_cast<std::size_t>(j)] = cur;
          way[static_cast<std::size_t>(j)] = j0;
        }
        if (minv[static_cast<std::size_t>(j)] < delta) {
          delta = minv[static_cast<std::size_t>(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[static_cast<std::size_t>(j)]) {
          u[static_cast<std::size_t>(p[static_cast<std::size_t>(j)])] += delta;
          v[static_cast<std::size_t>(j)] -= delta;
        } else {
          minv[static_cast<std::size_t>(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {  // augment along the path
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  for (int j = 1; j <= m; ++j) {
    const int i = p[static_cast<std::size_t>(j)];
    if (i == 0) continue;
    if (transposed) {
      result[static_cast<std::size_t>(j - 1)] = i - 1;
    } else {
      result[static_cast<std::size_t>(i - 1)] = j - 1;
    }
  }
  return result;
}

std::vector<int> solve_assignment_max(const Eigen::MatrixXd& score) {
  return solve_assignment(-score);
}

}  // namespace mrio
