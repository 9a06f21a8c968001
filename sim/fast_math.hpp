#pragma once
/// Float sine/cosine, arc cosine and logarithm for the radar simulator's inner loops: branch-free over the
/// ranges it uses (so a loop over antennas vectorises), no errno, no huge-argument reduction. Each is within
/// a few float ulps of the C library's on its range (tests/unit/test_fast_math.cpp holds them to it). The
/// polynomials are Cephes' single-precision ones (S. L. Moshier, Cephes Math Library, sinf.c, asinf.c,
/// logf.c); the same code gives the same bytes on every x86-64 compiler that does not contract to FMA.

#include <Eigen/Core>
#include <bit>
#include <cmath>
#include <cstdint>

namespace mrio::sim::fast {

/// sin and cos of x for |x| <= 100 (absolute error under 1e-7; past that the reduction loses ulps of x).
/// Cody-Waite reduction by pi/2 in three parts, then the quadrant's polynomial.
[[gnu::always_inline]] inline void sincos(float x, float& s, float& c) {
  constexpr float kTwoOverPi = 0.636619772367581343f;
  constexpr float kP1 = 1.5703125f, kP2 = 4.837512969970703125e-4f, kP3 = 7.549789948768648e-8f;
  const float jf = static_cast<float>(static_cast<int>(x * kTwoOverPi + (x >= 0.0f ? 0.5f : -0.5f)));
  const int j = static_cast<int>(jf);
  const float r = ((x - jf * kP1) - jf * kP2) - jf * kP3;  // in [-pi/4, pi/4]
  const float z = r * r;
  const float sp = r + r * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
  const float cp =
      1.0f - 0.5f * z + z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
  const bool swap = (j & 1) != 0;
  const float ss = swap ? cp : sp, cc = swap ? sp : cp;
  s = (j & 2) ? -ss : ss;
  c = ((j + 1) & 2) ? -cc : cc;
}

/// acos(x) for x in [-1, 1] (absolute error under 3e-7).
[[gnu::always_inline]] inline float acos(float x) {
  constexpr float kHalfPi = 1.57079632679489662f;
  const float a = x < 0.0f ? -x : x;
  const bool big = a > 0.5f;
  const float z = big ? 0.5f * (1.0f - a) : a * a;
  const float y = big ? std::sqrt(z) : a;
  const float p = ((((4.2163199048e-2f * z + 2.4181311049e-2f) * z + 4.5470025998e-2f) * z + 7.4953002686e-2f) * z +
                   1.6666752422e-1f) *
                      z * y +
                  y;                                  // asin(y) for y in [0, 0.5]
  const float acos_a = big ? 2.0f * p : kHalfPi - p;  // acos(|x|)
  return x < 0.0f ? 2.0f * kHalfPi - acos_a : acos_a;
}

/// ln(x) for a positive normal float x (relative error under 1e-7 where |ln x| > 0.001).
[[gnu::always_inline]] inline float log(float x) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
  const float m = std::bit_cast<float>((bits & 0x007FFFFFu) | 0x3F000000u);  // mantissa in [0.5, 1)
  const int low = m < 0.707106781186547524f;                                 // to [sqrt(1/2), sqrt(2))
  const int e = static_cast<int>(bits >> 23) - 126 - low;
  const float y = m + (low ? m : 0.0f) - 1.0f;
  const float z = y * y;
  float p = 7.0376836292e-2f;
  p = p * y - 1.1514610310e-1f;
  p = p * y + 1.1676998740e-1f;
  p = p * y - 1.2420140846e-1f;
  p = p * y + 1.4249322787e-1f;
  p = p * y - 1.6668057665e-1f;
  p = p * y + 2.0000714765e-1f;
  p = p * y - 2.4999993993e-1f;
  p = p * y + 3.3333331174e-1f;
  const float ef = static_cast<float>(e);
  return ((y * z * p + ef * -2.12194440e-4f) - 0.5f * z + y) + ef * 0.693359375f;
}

/// A pair of independent standard normals from 64 random bits (Box-Muller on two 24-bit uniforms: tails
/// reach 5.8 sigma, the power of a complex pair 16.6 times its mean).
[[gnu::always_inline]] inline void normal_pair(std::uint64_t bits, float& a, float& b) {
  // 24-bit integers as int32: the conversion SIMD has
  const float u1 = (static_cast<float>(static_cast<std::int32_t>(bits >> 40)) + 0.5f) * 5.9604644775390625e-8f;
  const float u2 = static_cast<float>(static_cast<std::int32_t>((bits >> 8) & 0xFFFFFFu)) * 5.9604644775390625e-8f;
  const float r = std::sqrt(-2.0f * log(u1));
  float s, c;
  sincos(6.28318530717958648f * u2, s, c);
  a = r * c;
  b = r * s;
}

/// n pairs of normals from n words of random bits, as normal_pair: a loop the compiler vectorises (where
/// sqrt need not set errno: the simulator builds with -fno-math-errno).
[[gnu::always_inline]] inline void normal_pairs(const std::uint64_t* bits, int n, float* a, float* b) {
  for (int i = 0; i < n; ++i) normal_pair(bits[i], a[i], b[i]);
}

/// R v rounded as Eigen's product of a Matrix3f and a Vector3f rounds it, r0 v0 + (r1 v1 + r2 v2) per row, but
/// inline wherever it is called (Eigen's is a call, compiled for the baseline x86-64, from the AVX2 frame code).
[[gnu::always_inline]] inline Eigen::Vector3f rotate(const Eigen::Matrix3f& R, const Eigen::Vector3f& v) {
  return Eigen::Vector3f(R(0, 0) * v.x() + (R(0, 1) * v.y() + R(0, 2) * v.z()),
                         R(1, 0) * v.x() + (R(1, 1) * v.y() + R(1, 2) * v.z()),
                         R(2, 0) * v.x() + (R(2, 1) * v.y() + R(2, 2) * v.z()));
}

}  // namespace mrio::sim::fast
