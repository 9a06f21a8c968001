#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "sim/fast_math.hpp"
#include "sim/rng.hpp"

namespace mrio::sim {
namespace {

// Each is held to the double-precision function at every float of a dense grid over the range it is used on.

TEST(FastMath, RotateRoundsAsEigensProduct) {
  // GIVEN random rotations' worth of matrices and vectors (the sums' order shows in about a third of the rows)
  Rng rng(31);
  int differ_from_left_to_right = 0;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Matrix3f R;
    for (int i = 0; i < 9; ++i) R(i) = static_cast<float>(rng.uniform(-1.0, 1.0));
    const Eigen::Vector3f v(static_cast<float>(rng.uniform(-5.0, 5.0)), static_cast<float>(rng.uniform(-5.0, 5.0)),
                            static_cast<float>(rng.uniform(-5.0, 5.0)));
    // THEN fast::rotate is Eigen's R * v to the bit
    const Eigen::Vector3f eigen = R * v, ours = fast::rotate(R, v);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(ours[i], eigen[i]) << "case " << k << " row " << i;
      differ_from_left_to_right += (R(i, 0) * v.x() + R(i, 1) * v.y()) + R(i, 2) * v.z() != eigen[i];
    }
  }
  // AND the order matters: summed left to right, many rows would round otherwise
  EXPECT_GT(differ_from_left_to_right, 1000);
}

TEST(FastMath, SinCosWithinTwoTenMillionthsOverThePhasesTheSimulatorTakes) {
  double worst = 0.0, worst_far = 0.0;
  for (int i = -4000000; i <= 4000000; ++i) {
    const float x = static_cast<float>(i) * 4.0e-6f * 3.14159265f;  // +-4 pi: carrier phases, pi w
    float s, c;
    fast::sincos(x, s, c);
    worst = std::max(
        {worst, std::fabs(s - std::sin(static_cast<double>(x))), std::fabs(c - std::cos(static_cast<double>(x)))});
  }
  for (int i = -1000000; i <= 1000000; ++i) {
    const float x = static_cast<float>(i) * 1.0e-4f;  // +-100
    float s, c;
    fast::sincos(x, s, c);
    worst_far = std::max(
        {worst_far, std::fabs(s - std::sin(static_cast<double>(x))), std::fabs(c - std::cos(static_cast<double>(x)))});
  }
  EXPECT_LT(worst, 2e-7);
  EXPECT_LT(worst_far, 2e-7);
  // The quadrants: exact signs and swaps at the axes.
  float s, c;
  fast::sincos(-1.5707964f, s, c);
  EXPECT_NEAR(s, -1.0f, 1e-7f);
  EXPECT_NEAR(c, 0.0f, 1e-7f);
  fast::sincos(3.1415927f, s, c);
  EXPECT_NEAR(s, 0.0f, 1e-7f);
  EXPECT_NEAR(c, -1.0f, 1e-7f);
}

TEST(FastMath, AcosWithinFourTenMillionthsOnMinusOneToOne) {
  double worst = 0.0;
  for (int i = -2000000; i <= 2000000; ++i) {
    const float x = static_cast<float>(i) * 5.0e-7f;
    worst = std::max(worst, std::fabs(fast::acos(x) - std::acos(static_cast<double>(x))));
  }
  EXPECT_LT(worst, 4e-7);  // the C library's acosf: 2.1e-7 (near pi a float ulp is 2.4e-7)
  EXPECT_NEAR(fast::acos(1.0f), 0.0f, 1e-7f);
  EXPECT_NEAR(fast::acos(-1.0f), 3.14159265f, 3e-7f);
  EXPECT_NEAR(fast::acos(0.0f), 1.57079633f, 1e-7f);
}

TEST(FastMath, LogWithinFloatRoundingFromTheSmallestUniformUpwards) {
  double worst_rel = 0.0, worst_abs = 0.0;
  for (int i = 0; i <= 2000000; ++i) {
    // Every binade from 2^-30 to 2^30, and densely around 1 where ln x passes 0.
    const float x = i < 1000000 ? std::ldexp(1.0f + static_cast<float>(i % 10000) * 1e-4f, i / 10000 * 60 / 100 - 30)
                                : 0.5f + static_cast<float>(i - 1000000) * 1.5e-6f;
    const double want = std::log(static_cast<double>(x));
    const double err = std::fabs(fast::log(x) - want);
    worst_abs = std::max(worst_abs, err);
    if (std::fabs(want) > 1e-3) worst_rel = std::max(worst_rel, err / std::fabs(want));
  }
  EXPECT_LT(worst_rel, 2e-7);
  EXPECT_LT(worst_abs, 5e-6);  // ln of 2^30, 20.8, to a few of its ulps
  EXPECT_EQ(fast::log(1.0f), 0.0f);
  EXPECT_NEAR(fast::log(5.9604645e-8f), -16.6355324f, 4e-6f);  // 2^-24
}

TEST(FastMath, NormalPairsAreIndependentStandardNormals) {
  // GIVEN 200,000 pairs from the simulator's generator
  Rng rng(42);
  const int n = 200000;
  double m = 0, v = 0, k4 = 0, ab = 0, tail = 0, mb = 0, vb = 0;
  for (int i = 0; i < n; ++i) {
    float a, b;
    fast::normal_pair(rng.next(), a, b);
    m += a, v += a * a, k4 += static_cast<double>(a) * a * a * a, ab += a * b, mb += b, vb += b * b;
    tail += std::fabs(a) > 3.0f;
  }
  m /= n, v /= n, k4 /= n, ab /= n, tail /= n, mb /= n, vb /= n;
  // THEN each is N(0, 1) to sampling error (4 sigma), with the Gaussian's tails and no correlation
  EXPECT_NEAR(m, 0.0, 0.01);
  EXPECT_NEAR(mb, 0.0, 0.01);
  EXPECT_NEAR(v, 1.0, 0.013);
  EXPECT_NEAR(vb, 1.0, 0.013);
  EXPECT_NEAR(k4 / (v * v), 3.0, 0.06);
  EXPECT_NEAR(tail, 0.0027, 0.0005);
  EXPECT_NEAR(ab, 0.0, 0.01);
}

}  // namespace
}  // namespace mrio::sim
