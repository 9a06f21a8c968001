// Calibration on exact synthetic data, where the answer is known to the last digit: the hand-eye wiring
// into OpenCV (frames and directions), the Doppler fit (its Jacobians), and both time-offset estimators.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/error.hpp"
#include "tools/calibrate/calibrate.hpp"

namespace mrio::calib {
namespace {

constexpr double kT0 = 1000.0;  // seconds

/// A body that turns, tilts about two axes and changes speed.
Eigen::Isometry3d body_pose(double t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.3 * t + 0.6 * std::sin(0.4 * t), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.12 * std::sin(0.9 * t), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(0.10 * std::sin(1.3 * t + 0.5), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(2.0 * std::cos(0.3 * t), 1.5 * std::sin(0.5 * t), 0.5 + 0.05 * std::sin(t));
  return T;
}

Eigen::Isometry3d extrinsic() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-0.035, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.15, -0.03, 0.2);
  return X;
}

Trajectory body_truth(double duration) {
  Trajectory gt;
  for (double t = 0.0; t <= duration + 1e-9; t += 0.005)
    gt.push_back(StampedPose::from_isometry(seconds_to_ns(kT0 + t), body_pose(t)));
  return gt;
}

/// Body-frame velocity and angular velocity at t, by a fine central difference.
void body_motion(double t, Eigen::Vector3d& v, Eigen::Vector3d& w) {
  const double h = 1e-5;
  const Eigen::Isometry3d a = body_pose(t - h), b = body_pose(t + h), c = body_pose(t);
  v = c.linear().transpose() * (b.translation() - a.translation()) / (2 * h);
  const Eigen::AngleAxisd d(Eigen::Matrix3d(a.linear().transpose() * b.linear()));
  w = d.axis() * d.angle() / (2 * h);
}

double angle_deg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI;
}

TEST(Calibration, HandEyeRecoversTheExtrinsicFromExactOdometry) {
  const Trajectory gt = body_truth(30.0);
  const Eigen::Isometry3d X = extrinsic();
  // Radar odometry starts at identity wherever the radar was: T_odom_radar = (T_wb(0) X)^-1 T_wb(t) X.
  const Eigen::Isometry3d origin = (body_pose(0.0) * X).inverse();
  Trajectory radar;
  for (double t = 0.0; t <= 30.0; t += 0.05)
    radar.push_back(StampedPose::from_isometry(seconds_to_ns(kT0 + t), origin * body_pose(t) * X));
  const HandEyeResult r = hand_eye(gt, radar);
  EXPECT_GT(r.windows, 20);
  EXPECT_LT(angle_deg(X.linear().transpose() * r.T_body_radar.linear()), 0.05);
  EXPECT_LT((X.translation() - r.T_body_radar.translation()).norm(), 1e-3);
}

TEST(Calibration, HandEyeRefusesMotionWithoutRotation) {
  Trajectory gt, radar;
  for (double t = 0.0; t <= 10.0; t += 0.05) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.4 * t, 0, 0);
    gt.push_back(StampedPose::from_isometry(seconds_to_ns(kT0 + t), T));
    radar.push_back(StampedPose::from_isometry(seconds_to_ns(kT0 + t), T));
  }
  EXPECT_THROW(hand_eye(gt, radar), Error);
}

TEST(Calibration, DopplerRecoversExtrinsicAndTimeOffsetFromExactEgoVelocities) {
  // GIVEN scans of static points whose Doppler is exactly that of the radar's motion, stamped 12 ms late
  const Eigen::Isometry3d X = extrinsic();
  Dataset ds;
  ds.groundtruth = body_truth(40.0);
  std::uint64_t seed = 99;
  auto rnd = [&]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < 700; ++k) {
    const double t = 2.0 + 0.05 * k;
    Eigen::Vector3d v_b, w_b;
    body_motion(t, v_b, w_b);
    const Eigen::Vector3d v_r = X.linear().transpose() * (v_b + w_b.cross(X.translation()));
    RadarScan s;
    s.t = seconds_to_ns(kT0 + t + 0.012);
    s.frame = static_cast<std::uint64_t>(k);
    for (int i = 0; i < 25; ++i) {
      const double az = (rnd() - 0.5) * 2.0, el = (rnd() - 0.5) * 0.6;
      const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      RadarDetection d;
      d.p_radar = (3.0 + 5.0 * rnd()) * u;
      d.doppler_mps = -u.dot(v_r);
      d.snr_db = 30.0;
      s.detections.push_back(d);
    }
    ds.radar.push_back(std::move(s));
  }
  // WHEN the Doppler calibration runs against the truth
  const DopplerCalibResult r = doppler_calibration(ds, *ds.groundtruth);
  // THEN it finds the extrinsic and the offset
  EXPECT_LT(angle_deg(X.linear().transpose() * r.T_body_radar.linear()), 0.05);
  EXPECT_LT((X.translation() - r.T_body_radar.translation()).norm(), 2e-3);
  EXPECT_NEAR(r.time_offset_s, 0.012, 1e-3);
  EXPECT_GT(r.scans, 600);
}

TEST(Calibration, AngularSpeedGivesTheTimeOffset) {
  const Eigen::Isometry3d X = extrinsic();
  std::vector<ImuSample> imu;
  for (double t = 0.0; t <= 40.0; t += 0.005) {
    ImuSample s;
    s.t = seconds_to_ns(kT0 + t);
    Eigen::Vector3d v;
    body_motion(t, v, s.gyro);
    imu.push_back(s);
  }
  Trajectory radar;  // radar stamps run 20 ms late
  for (double t = 1.0; t <= 39.0; t += 0.05)
    radar.push_back(StampedPose::from_isometry(seconds_to_ns(kT0 + t + 0.020), body_pose(t) * X));
  const TimeOffsetResult r = estimate_time_offset(radar, imu, 0.1, 0.002);
  EXPECT_NEAR(r.offset_s, 0.020, 2e-3);
  EXPECT_GT(r.correlation, 0.99);
}

}  // namespace
}  // namespace mrio::calib
