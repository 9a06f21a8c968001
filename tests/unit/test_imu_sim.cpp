#include <gtest/gtest.h>

#include <cmath>

#include "estimator/geometry.hpp"
#include "estimator/updaters/baro.hpp"
#include "sim/baro_sim.hpp"
#include "sim/imu_sim.hpp"

namespace mrio::sim {
namespace {

MotionConfig turning_motion() {
  MotionConfig c;
  c.segments = {{MotionSegment::Type::kStraight, 1.5},
                {MotionSegment::Type::kArc, 0.0, 1.0, 2.0},
                {MotionSegment::Type::kTurn, 0.0, 0.0, 1.0}};
  c.vibration = {0.5, 0.003, 1.5};
  return c;
}

Eigen::Isometry3d imu_mount() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = so3_exp(Eigen::Vector3d(0.02, -0.05, 0.3));
  T.translation() = Eigen::Vector3d(0.1, -0.05, 0.08);
  return T;
}

TEST(ImuSim, AtRestMeasuresGravityUpAndNoRotation) {
  MotionConfig c;
  c.segments = {{MotionSegment::Type::kPause, 0.0, 0.0, 0.0, 1.0}};
  const MotionTrajectory m(c);
  const ImuSample s = ideal_imu_reading(m.state(0.5), Eigen::Isometry3d::Identity(), 9.81);
  EXPECT_LT((s.accel - Eigen::Vector3d(0, 0, 9.81)).norm(), 1e-12);
  EXPECT_LT(s.gyro.norm(), 1e-12);
}

TEST(ImuSim, StrapdownIntegrationOfExactReadingsRecoversTheMotion) {
  // GIVEN exact IMU readings of a mounted, lever-armed IMU on a turning, vibrating body
  const MotionTrajectory m(turning_motion());
  ImuSimConfig cfg;
  cfg.noise = false;
  cfg.rate_hz = 1000.0;
  const Eigen::Isometry3d T_bi = imu_mount();
  const auto imu = simulate_imu(m, T_bi, cfg, 1, 0);
  // WHEN integrated (midpoint rule) from the true initial state of the IMU
  const MotionState s0 = m.state(0);
  const Eigen::Isometry3d T_wi0 = s0.T_world_body * T_bi;
  Eigen::Matrix3d R = T_wi0.linear();
  Eigen::Vector3d p = T_wi0.translation();
  Eigen::Vector3d v = s0.v_world + s0.T_world_body.linear() * s0.omega_body.cross(T_bi.translation());
  const Eigen::Vector3d g(0, 0, -9.81);
  const double dt = 1.0 / cfg.rate_hz;
  for (std::size_t i = 0; i + 1 < imu.size(); ++i) {
    const Eigen::Vector3d w = 0.5 * (imu[i].gyro + imu[i + 1].gyro);
    const Eigen::Matrix3d R1 = R * so3_exp(w * dt);
    const Eigen::Vector3d a = 0.5 * (R * imu[i].accel + R1 * imu[i + 1].accel) + g;
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    R = R1;
  }
  // THEN the IMU ends where the body motion puts it
  const double t_end = static_cast<double>(imu.size() - 1) * dt;
  const Eigen::Isometry3d T_wi = m.state(t_end).T_world_body * T_bi;
  EXPECT_LT((p - T_wi.translation()).norm(), 0.01) << "after " << t_end << " s";
  EXPECT_LT(rotation_angle(R.transpose() * T_wi.linear()), 1e-4);
}

TEST(ImuSim, WhiteNoiseHasTheDiscreteSigmaOfItsDensity) {
  MotionConfig c;
  c.segments = {{MotionSegment::Type::kPause, 0.0, 0.0, 0.0, 60.0}};
  const MotionTrajectory m(c);
  ImuSimConfig cfg;
  cfg.gyroscope_random_walk = 0.0;
  cfg.accelerometer_random_walk = 0.0;
  cfg.initial_gyro_bias.setZero();
  cfg.initial_accel_bias.setZero();
  const auto imu = simulate_imu(m, Eigen::Isometry3d::Identity(), cfg, 42, 0);
  double sg = 0, sa = 0;
  for (const auto& s : imu) {
    sg += s.gyro.squaredNorm();
    sa += (s.accel - Eigen::Vector3d(0, 0, 9.81)).squaredNorm();
  }
  const double n = 3.0 * static_cast<double>(imu.size());
  const double dt = 1.0 / cfg.rate_hz;
  EXPECT_NEAR(std::sqrt(sg / n), cfg.gyroscope_noise_density / std::sqrt(dt),
              0.02 * cfg.gyroscope_noise_density / std::sqrt(dt));
  EXPECT_NEAR(std::sqrt(sa / n), cfg.accelerometer_noise_density / std::sqrt(dt),
              0.02 * cfg.accelerometer_noise_density / std::sqrt(dt));
}

TEST(ImuSim, BiasRandomWalkGrowsWithTheSquareRootOfTime) {
  // Over many seeds the gyro bias drift after T seconds has std sigma_b sqrt(T).
  MotionConfig c;
  c.segments = {{MotionSegment::Type::kPause, 0.0, 0.0, 0.0, 20.0}};
  const MotionTrajectory m(c);
  ImuSimConfig cfg;
  cfg.gyroscope_noise_density = 0.0;
  cfg.initial_gyro_bias.setZero();
  double sum_sq = 0;
  const int runs = 200;
  for (int seed = 1; seed <= runs; ++seed) {
    const auto imu = simulate_imu(m, Eigen::Isometry3d::Identity(), cfg, static_cast<std::uint64_t>(seed), 0);
    sum_sq += imu.back().gyro.squaredNorm();
  }
  const double expected = cfg.gyroscope_random_walk * std::sqrt(m.duration_s());
  EXPECT_NEAR(std::sqrt(sum_sq / (3.0 * runs)), expected, 0.12 * expected);
}

TEST(ImuSim, SameSeedSameSamplesOtherSeedOthers) {
  const MotionTrajectory m(turning_motion());
  ImuSimConfig cfg;
  cfg.timestamp_jitter_s = 1e-4;
  const auto a = simulate_imu(m, imu_mount(), cfg, 5, 1000);
  const auto b = simulate_imu(m, imu_mount(), cfg, 5, 1000);
  const auto c = simulate_imu(m, imu_mount(), cfg, 6, 1000);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_EQ(a[i].gyro, b[i].gyro);
    EXPECT_EQ(a[i].accel, b[i].accel);
    differs |= a[i].accel != c[i].accel;
    if (i > 0) {
      EXPECT_GT(a[i].t, a[i - 1].t);
    }
  }
  EXPECT_TRUE(differs);
}

// The barometer reads the body's height through the standard atmosphere; its noise, steps and drift are the
// configured ones, from its own seed.
TEST(BaroSim, ReadsTheHeightWithItsNoiseStepsAndDrift) {
  MotionConfig mc = turning_motion();
  mc.vibration = {0.0, 0.2, 0.5};  // the body bobs 0.2 m at 0.5 Hz
  const MotionTrajectory m(mc);
  BaroSimConfig exact;
  exact.noise_m = 0.0;
  exact.resolution_pa = 0.0;
  exact.drift_random_walk = 0.0;
  const auto e = simulate_baro(m, exact, 3, 1000);
  ASSERT_GT(e.size(), 100u);
  EXPECT_NEAR(static_cast<double>(e.size() - 1) / m.duration_s(), exact.rate_hz, 1.0);
  double span = 0.0;
  for (const BaroSample& b : e) {
    const double z = m.state(ns_to_seconds(b.t - 1000)).T_world_body.translation().z();
    EXPECT_NEAR(barometric_height_m(b.pressure_pa, exact.reference_pa), z, 1e-6);
    span = std::max(span, std::abs(z));
  }
  EXPECT_GT(span, 0.1);

  BaroSimConfig noisy = exact;
  noisy.noise_m = 0.9;
  noisy.resolution_pa = 1.0;
  noisy.drift_rate_mps = 0.01;
  double s1 = 0.0, s2 = 0.0, late = 0.0;
  int n = 0, n_late = 0;
  const auto a = simulate_baro(m, noisy, 3, 1000);
  for (const BaroSample& b : a) {
    EXPECT_EQ(b.pressure_pa, std::round(b.pressure_pa));  // 1 Pa steps
    const double t = ns_to_seconds(b.t - 1000);
    const double err = barometric_height_m(b.pressure_pa, noisy.reference_pa) -
                       m.state(t).T_world_body.translation().z() - noisy.drift_rate_mps * t;
    s1 += err;
    s2 += err * err;
    ++n;
    if (t > 0.5 * m.duration_s()) late += err, ++n_late;
  }
  const double mean = s1 / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(sd, std::hypot(0.9, 0.083 / std::sqrt(12.0)), 0.1);  // white noise and 1 Pa (8 cm) steps
  EXPECT_LT(std::abs(mean), 4.0 * sd / std::sqrt(n));            // the drift is the configured one, nothing more
  EXPECT_LT(std::abs(late / n_late), 5.0 * sd / std::sqrt(n_late));

  // A random walk of 0.1 m/sqrt(s) spreads the late readings over seeds as sqrt(t) predicts.
  BaroSimConfig walk = exact;
  walk.drift_random_walk = 0.1;
  double sq = 0.0;
  const int seeds = 300;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto w = simulate_baro(m, walk, static_cast<std::uint64_t>(seed), 0);
    const double t = ns_to_seconds(w.back().t);
    const double err = barometric_height_m(w.back().pressure_pa, walk.reference_pa) - m.state(t).T_world_body.translation().z();
    sq += err * err;
  }
  const double expected = 0.1 * std::sqrt(m.duration_s());
  EXPECT_NEAR(std::sqrt(sq / seeds), expected, 0.15 * expected);

  // Same seed, same bytes; another seed, other noise.
  const auto b = simulate_baro(m, noisy, 3, 1000), c = simulate_baro(m, noisy, 4, 1000);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace mrio::sim
