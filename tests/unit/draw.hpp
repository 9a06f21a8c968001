#pragma once
/// Random test vectors drawn in one order for every compiler. Eigen::Vector3d(n(rng), n(rng), n(rng))
/// leaves the order of the three draws to the compiler (GCC evaluates arguments right to left, clang
/// left to right), so the same seed gave different test data under the two. draw_zyx draws z, then y,
/// then x: GCC's order, the one the tests' thresholds were chosen with.

#include <Eigen/Core>

namespace mrio::test {

template <typename Dx, typename Dy, typename Dz, typename G>
Eigen::Vector3d draw_zyx(Dx& dx, Dy& dy, Dz& dz, G& g) {
  const double z = dz(g);
  const double y = dy(g);
  const double x = dx(g);
  return {x, y, z};
}

}  // namespace mrio::test
