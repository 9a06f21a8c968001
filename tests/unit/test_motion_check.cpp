// The learned model's check against the Doppler: silent while the model's velocity agrees within the noise
// of both, a mismatch on the scan where a steady disagreement fills its window, robust to a single wild
// scan, and exact about carrying the radar's velocity into the body (rotated mounting, lever arm, rate).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/geometry.hpp"
#include "estimator/motion_check.hpp"
#include "estimator/time.hpp"

namespace mrio {
namespace {

// Upside down, looking 45 deg right, 3 cm off the IMU: the handheld bag's kind of mounting.
Eigen::Isometry3d mounting() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = so3_exp(Eigen::Vector3d(M_PI, 0.0, 0.0)) * so3_exp(Eigen::Vector3d(0.0, 0.0, M_PI / 4.0));
  T.translation() = Eigen::Vector3d(0.03, 0.03, -0.06);
  return T;
}

// The radar's velocity (radar frame) of a body moving at v_body and turning at w.
EgoVelocityResult doppler_of(const Eigen::Vector3d& v_body, const Eigen::Vector3d& w, double sigma) {
  const Eigen::Isometry3d T = mounting();
  EgoVelocityResult e;
  e.valid = true;
  e.v_radar = T.linear().transpose() * (v_body + w.cross(T.translation()));
  e.covariance = sigma * sigma * Eigen::Matrix3d::Identity();
  e.inliers = 30;
  return e;
}

BodyVelocityObservation lateral_vertical(const Eigen::Vector3d& v_body) {
  BodyVelocityObservation o;
  o.v_body = v_body;
  o.axes = {false, true, true};
  return o;
}

TEST(MotionCheck, ExactVelocitiesThroughARotatedMountingWithLeverArmAgree) {
  MotionCheck c(MotionCheckConfig{});
  const Eigen::Vector3d v(1.2, -0.3, 0.1), w(0.1, -0.2, 0.9);
  const MotionCheckResult r = c.check(lateral_vertical(v), doppler_of(v, w, 0.05), mounting(), w, false);
  ASSERT_TRUE(r.result.attempted);
  EXPECT_TRUE(r.result.accepted);
  EXPECT_EQ(r.result.dof, 2);
  EXPECT_LT(r.nis, 1e-18);
  EXPECT_TRUE(std::isnan(r.result.nis)) << "the check is not a filter innovation: no NIS for the health report";
  // Leaving out the lever arm's omega x t (4.6 cm/s here) would show: the same velocities with the rate flipped.
  MotionCheck c2(MotionCheckConfig{});
  EXPECT_GT(c2.check(lateral_vertical(v), doppler_of(v, w, 0.005), mounting(), -w, false).nis, 0.05);
}

TEST(MotionCheck, HonestNoiseDisagreesAtItsQuantileRateAndNeverCallsAMismatch) {
  const MotionCheckConfig cfg;
  MotionCheck c(cfg);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const double sd = 0.05;  // the Doppler's sigma per axis
  int attempted = 0, disagreed = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d v(1.0 + 0.3 * std::sin(0.01 * i), 0.2 * std::cos(0.02 * i), 0.0), w(0.0, 0.0, 0.5);
    const Eigen::Vector3d model = v + cfg.tolerance_mps * Eigen::Vector3d(n(rng), n(rng), n(rng));
    EgoVelocityResult d = doppler_of(v, w, sd);
    d.v_radar += sd * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const MotionCheckResult r = c.check(lateral_vertical(model), d, mounting(), w, false);
    ASSERT_FALSE(r.mismatch) << "scan " << i;
    attempted += r.result.attempted;
    disagreed += r.result.attempted && !r.result.accepted;
  }
  EXPECT_EQ(attempted, 5000);
  EXPECT_NEAR(static_cast<double>(disagreed) / attempted, 1.0 - cfg.scan_quantile, 0.015);
}

TEST(MotionCheck, ASteadyDisagreementIsAMismatchOnTheScanThatFillsTheWindowAndOnlyThen) {
  const MotionCheckConfig cfg;
  MotionCheck c(cfg);
  const Eigen::Vector3d v(1.3, 0.0, 0.0), w(0.0, 0.0, 0.7);
  // A handheld sensor walking with a sideways sway the model does not know: 0.5 m/s lateral.
  const Eigen::Vector3d truth(1.3, 0.5, 0.0);
  int first = -1, mismatches = 0;
  std::string reason;
  for (int i = 0; i < 40; ++i) {
    const MotionCheckResult r = c.check(lateral_vertical(v), doppler_of(truth, w, 0.05), mounting(), w, false);
    EXPECT_FALSE(r.result.accepted);
    EXPECT_EQ(r.result.reason, "disagrees");
    if (r.mismatch) {
      ++mismatches;
      if (first < 0) first = i, reason = r.reason;
    }
  }
  EXPECT_EQ(first, cfg.window_scans - 1) << "the first scan at which the window is full";
  EXPECT_EQ(mismatches, 1) << "reported once";
  EXPECT_NE(reason.find("20 of the last 20 scans"), std::string::npos) << reason;
}

TEST(MotionCheck, OneWildScanAmongAgreeingOnesIsNoMismatch) {
  MotionCheck c(MotionCheckConfig{});
  const Eigen::Vector3d v(1.0, 0.0, 0.0), w = Eigen::Vector3d::Zero();
  for (int i = 0; i < 60; ++i) {
    // every 7th scan a multipath-ruined fit 3 m/s off
    const Eigen::Vector3d seen = i % 7 == 3 ? Eigen::Vector3d(1.0, 3.0, -2.0) : v;
    EXPECT_FALSE(c.check(lateral_vertical(v), doppler_of(seen, w, 0.05), mounting(), w, false).mismatch);
  }
  EXPECT_LE(c.disagreeing(), 3);
}

TEST(MotionCheck, NothingToCompareIsNotAttempted) {
  MotionCheck c(MotionCheckConfig{});
  const Eigen::Vector3d v(1.0, 0.5, 0.0), w = Eigen::Vector3d::Zero();
  EXPECT_FALSE(c.check(std::nullopt, doppler_of(v, w, 0.05), mounting(), w, false).result.attempted);
  EgoVelocityResult none;
  EXPECT_FALSE(c.check(lateral_vertical(v), none, mounting(), w, false).result.attempted);
  // standing still both are zero: no evidence either way
  EXPECT_FALSE(c.check(lateral_vertical(Eigen::Vector3d::Zero()), doppler_of(v, w, 0.05), mounting(), w, true)
                   .result.attempted);
  // a fit from a handful of points (a ghost-locked RANSAC) is no evidence against the model
  EgoVelocityResult few = doppler_of(Eigen::Vector3d(1.0, -3.0, 2.0), w, 0.05);
  few.inliers = MotionCheckConfig{}.min_inliers - 1;
  EXPECT_FALSE(c.check(lateral_vertical(v), few, mounting(), w, false).result.attempted);
  BodyVelocityObservation no_axes;
  EXPECT_FALSE(c.check(no_axes, doppler_of(v, w, 0.05), mounting(), w, false).result.attempted);
  MotionCheckConfig off;
  off.enabled = false;
  MotionCheck c2(off);
  EXPECT_FALSE(c2.check(lateral_vertical(Eigen::Vector3d::Zero()), doppler_of(v, w, 0.05), mounting(), w, false)
                   .result.attempted);
  EXPECT_EQ(c.compared(), 0);
}

// 200 Hz gyro samples from t_from to t_to seconds: roll and pitch rates swaying at 1.9 Hz with amplitude
// `amplitude` [rad/s] (RMS amplitude / sqrt(2)) on top of a constant turn (which the check must ignore).
std::vector<ImuSample> swaying(double t_from, double t_to, double amplitude) {
  std::vector<ImuSample> out;
  for (double t = t_from; t < t_to - 1e-9; t += 0.005) {
    ImuSample s;
    s.t = seconds_to_ns(t);
    s.gyro = Eigen::Vector3d(0.02 + amplitude * std::sin(2 * M_PI * 1.9 * t),
                             -0.01 + amplitude * std::cos(2 * M_PI * 1.9 * t), 0.5);
    s.accel = Eigen::Vector3d(0.0, 0.0, 9.81);
    out.push_back(s);
  }
  return out;
}

TEST(MotionCheck, RollAndPitchRatesFarOutsideTheTrainingDataAreAMismatchOnceTheWindowIsFull) {
  const Eigen::Vector2d trained(0.04, 0.05);  // the shipped model's training sigma of the x, y rates [rad/s]
  MotionCheckConfig c;                        // 3x allowed over 2 s
  {
    // GIVEN a ground vehicle's vibration, 1.2x the training sigma (0.054 rad/s RMS), and a steady turn
    MotionCheck m(c, trained);
    const auto imu = swaying(0.0, 10.0, 0.054 * std::sqrt(2.0));
    // THEN no scan of 10 s calls a mismatch, and the ratio is the RMS over the sigma
    for (double t = 0.05; t <= 10.0; t += 0.05) EXPECT_FALSE(m.check_inputs(imu, seconds_to_ns(t))) << t;
    EXPECT_NEAR(m.sway_ratio(), std::sqrt(0.5 * (std::pow(0.054 / 0.04, 2) + std::pow(0.054 / 0.05, 2))), 0.02);
  }
  {
    // GIVEN a hand's sway, 0.25 rad/s RMS (5-6x)
    MotionCheck m(c, trained);
    const auto imu = swaying(0.0, 10.0, 0.25 * std::sqrt(2.0));
    // THEN nothing is said until the 2 s window is (nine tenths) full, then one mismatch naming the rates,
    // and nothing after it
    int said = 0;
    double at = -1.0;
    for (double t = 0.05; t <= 10.0 + 1e-9; t += 0.05) {
      if (const auto why = m.check_inputs(imu, seconds_to_ns(t))) {
        ++said;
        at = t;
        EXPECT_NE(why->find("roll and pitch rates"), std::string::npos) << *why;
      }
    }
    EXPECT_EQ(said, 1);
    EXPECT_NEAR(at, 1.8, 0.06);
    EXPECT_GT(m.sway_ratio(), 5.0);
  }
  {
    // AND switched off (ratio 0), or without training statistics (a physical model), it says nothing
    MotionCheckConfig off = c;
    off.max_sway_ratio = 0.0;
    MotionCheck a(off, trained), b(c);
    const auto imu = swaying(0.0, 4.0, 0.5);
    EXPECT_FALSE(a.check_inputs(imu, seconds_to_ns(4.0)));
    EXPECT_FALSE(b.check_inputs(imu, seconds_to_ns(4.0)));
  }
}

}  // namespace
}  // namespace mrio
