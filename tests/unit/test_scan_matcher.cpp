// The registration's covariance means what the scene constrains, and the accelerometer's gravity update
// keeps the tilt where radar alone cannot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "estimator/geometry.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/scan_matcher.hpp"

namespace mrio {
namespace {

TEST(RadarPointCovariance, RangeAlongTheLineOfSightAnglesTimesRangeAcross) {
  RadarPointNoise n;
  n.range_sigma_m = 0.04;
  n.azimuth_sigma_deg = 2.0;
  n.elevation_sigma_deg = 6.0;
  const Eigen::Vector3d p(4.0, 3.0, 0.0);  // 5 m away, 36.9 deg to the left, level
  const Eigen::Matrix3d C = radar_point_covariance(p, n);
  const Eigen::Vector3d u = p.normalized();
  const Eigen::Vector3d across(-0.6, 0.8, 0.0);
  EXPECT_NEAR(u.dot(C * u), 0.04 * 0.04, 1e-12);
  EXPECT_NEAR(across.dot(C * across), std::pow(5.0 * deg_to_rad(2.0), 2), 1e-12);
  EXPECT_NEAR(C(2, 2), std::pow(5.0 * deg_to_rad(6.0), 2), 1e-12);
  EXPECT_NEAR(u.dot(C * Eigen::Vector3d::UnitZ()), 0.0, 1e-12);
  EXPECT_LT((C - C.transpose()).norm(), 1e-15);
}

// A corridor: two walls 1.5 m either side of the x axis, 1 m below to 1 m above the sensor, sampled with
// a little noise over x in [x0, x1].
std::vector<Eigen::Vector3d> corridor(std::mt19937& rng, int n, double x0, double x1) {
  std::uniform_real_distribution<double> x(x0, x1), z(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double wall = (i % 2 ? 1.5 : -1.5);
    const double pz = z(rng), py = wall + noise(rng), px = x(rng);  // z, y, x: see tests/unit/draw.hpp
    pts.emplace_back(px, py, pz);
  }
  return pts;
}

// Registers a scan of the corridor ahead (2-7 m, as a radar sees it, from 3 cm off) and returns the position sigmas of
// the result. With radar_noise the scan's points carry the covariance of detections seen from the origin.
Eigen::Vector3d position_sigmas(MatcherConfig c, bool radar_noise) {
  std::mt19937 rng(7);
  c.map_voxel_m = 0.05;
  ScanMatcher m(c);
  EXPECT_TRUE(m.maybe_add_keyframe(corridor(rng, 1000, -3.0, 10.0), Eigen::Isometry3d::Identity(), 0.0));
  const std::vector<Eigen::Vector3d> scan = corridor(rng, 60, 2.0, 7.0);
  std::vector<Eigen::Matrix3d> covs;
  if (radar_noise)
    for (const auto& p : scan) covs.push_back(radar_point_covariance(p, RadarPointNoise{}));
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation() = Eigen::Vector3d(0.0, 0.03, 0.0);
  const ScanMatchResult r = m.match(scan, guess, covs);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.T_world_body.translation().y(), 0.0, 0.05);  // the walls fix the lateral position
  return r.covariance.diagonal().head<3>().cwiseSqrt();
}

TEST(ScanMatcherCovariance, CoarseElevationLeavesTheHeightUncertain) {
  // GIVEN a corridor and a scan whose points carry the radar's noise (elevation 3x coarser than azimuth),
  // WHEN registered with the default distribution model, THEN the height is far less certain than the
  // lateral position, for NDT and ICP alike, and relatively more so than the isotropic point-to-point
  // model says (whose marginals differ only through the lever arm of the points ahead).
  for (MatcherType type : {MatcherType::kNdt, MatcherType::kIcp}) {
    MatcherConfig c;
    c.type = type;
    const Eigen::Vector3d d = position_sigmas(c, true);
    c.covariance = MatcherCovariance::kPointToPoint;
    const Eigen::Vector3d p = position_sigmas(c, false);
    EXPECT_GT(d.z(), 3.0 * d.y()) << d.transpose();
    EXPECT_GT(d.z() / d.y(), 2.0 * p.z() / p.y()) << d.transpose() << " vs " << p.transpose();
  }
}

TEST(ScanMatcherCovariance, WideNeighbourhoodSeesTheUnconstrainedCorridorAxis) {
  // GIVEN exact points and a neighbourhood wide enough to see the walls' extent (64 neighbours), THEN the
  // corridor axis is relatively less certain against the lateral position than point-to-point says.
  MatcherConfig c;
  c.type = MatcherType::kIcp;
  c.covariance_neighbours = 64;
  const Eigen::Vector3d d = position_sigmas(c, false);
  c.covariance = MatcherCovariance::kPointToPoint;
  const Eigen::Vector3d p = position_sigmas(c, false);
  EXPECT_GT(d.x() / d.y(), 2.0 * p.x() / p.y()) << d.transpose() << " vs " << p.transpose();
  EXPECT_GT(d.z() / d.y(), 2.0 * p.z() / p.y()) << d.transpose() << " vs " << p.transpose();
}

// A sparse room as a radar maps it: three walls and a cabinet, about 4 points per square metre.
std::vector<Eigen::Vector3d> sparse_room(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = u(rng), z = -0.5 + 1.5 * u(rng);
    switch (i % 4) {
      case 0: pts.emplace_back(6.0 + noise(rng), -3.0 + 6.0 * a, z); break;  // wall ahead
      case 1: pts.emplace_back(8.0 * a - 1.0, 3.0 + noise(rng), z); break;   // left wall
      case 2: pts.emplace_back(8.0 * a - 1.0, -3.0 + noise(rng), z); break;  // right wall
      default: pts.emplace_back(3.0 + noise(rng), 1.0 + 0.6 * a, z); break;  // a cabinet's face
    }
  }
  return pts;
}

TEST(ScanMatcherNdt, SparseMapNeedsCellsOfThreePoints) {
  // Maps of 200-300 points over ~60 m^2 of surface: most 1 m cells hold 3-5 points. PCL's default of 6
  // points per cell leaves much of such a map without Gaussians; 3 (the least a covariance needs) keeps it.
  // Over 40 random maps, scans and offsets (up to 15 cm, 3 deg), the mean error with 3 is the smaller.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> off(-0.15, 0.15), yaw(-0.05, 0.05);
  double sum3 = 0.0, sum6 = 0.0;
  const int trials = 40;
  for (int k = 0; k < trials; ++k) {
    const std::vector<Eigen::Vector3d> map = sparse_room(rng, 200 + 100 * (k % 2));
    const std::vector<Eigen::Vector3d> scan = sparse_room(rng, 30);
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    const double dy = off(rng), dx = off(rng);  // y, x: see tests/unit/draw.hpp
    truth.translation() = Eigen::Vector3d(dx, dy, 0.0);
    truth.linear() = so3_exp(Eigen::Vector3d(0.0, 0.0, yaw(rng)));
    std::vector<Eigen::Vector3d> moved;
    for (const auto& p : scan) moved.push_back(truth.inverse() * p);
    auto error_with = [&](int min_points) {
      MatcherConfig c;
      c.map_voxel_m = 0.05;
      c.ndt_min_points_per_cell = min_points;
      ScanMatcher m(c);
      EXPECT_TRUE(m.maybe_add_keyframe(map, Eigen::Isometry3d::Identity(), 0.0));
      const ScanMatchResult r = m.match(moved, Eigen::Isometry3d::Identity(), {});
      // Not converged: the guess stands, as in the pipeline.
      const Eigen::Isometry3d T = r.converged ? r.T_world_body : Eigen::Isometry3d::Identity();
      return (T.translation() - truth.translation()).head<2>().norm();
    };
    sum3 += error_with(3);
    sum6 += error_with(6);
  }
  std::printf("mean error: 3 points %.4f m, 6 points %.4f m\n", sum3 / trials, sum6 / trials);
  EXPECT_LT(sum3, 0.8 * sum6);
}

// Keyframes along a line, one marker point each (5 m to the left of the pose), then back to the start.
// Returns the markers at whole x the map holds after the return.
std::vector<int> markers_after_return(const MatcherConfig& c, double back_to_x) {
  ScanMatcher m(c);
  const std::vector<Eigen::Vector3d> marker = {Eigen::Vector3d(0.0, 5.0, 0.0)};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 10; ++k) {
    T.translation().x() = k;
    EXPECT_TRUE(m.maybe_add_keyframe(marker, T, k));
  }
  T.translation().x() = back_to_x;
  EXPECT_TRUE(m.maybe_add_keyframe(marker, T, 10.0));
  std::vector<int> held;
  for (const Eigen::Vector3d& p : m.map_points()) {
    if (std::abs(p.x() - std::round(p.x())) < 0.05) held.push_back(static_cast<int>(std::lround(p.x())));
  }
  std::sort(held.begin(), held.end());
  return held;
}

TEST(ScanMatcherMap, APlaceSeenBeforeJoinsTheMapAgainWithinTheRevisitRadius) {
  // GIVEN a window of 3 keyframes laid 1 m apart along x = 0..9, and the platform back at x = 0.2
  MatcherConfig c;
  c.max_keyframes = 3;
  c.keyframe_interval_s = 0.0;
  // WITHOUT revisits the map is the window: x = 8, 9 and the new keyframe (whose marker, off the integers,
  // is not counted)
  c.revisit_radius_m = 0.0;
  EXPECT_EQ(markers_after_return(c, 3.5), (std::vector<int>{8, 9}));
  // WITH a 2 m revisit radius the archived keyframes within 2 m come back: x = 0, 1 (and 2 at 1.8 m)
  c.revisit_radius_m = 2.0;
  EXPECT_EQ(markers_after_return(c, 0.2), (std::vector<int>{0, 1, 2, 8, 9}));
  // nearest first, at most max_revisit_keyframes of them
  c.max_revisit_keyframes = 2;
  EXPECT_EQ(markers_after_return(c, 0.2), (std::vector<int>{0, 1, 8, 9}));
  // and the archive keeps only the newest max_archived_keyframes (x = 6, 7): nothing near the start is left
  c.max_revisit_keyframes = 50;
  c.max_archived_keyframes = 2;
  EXPECT_EQ(markers_after_return(c, 0.2), (std::vector<int>{8, 9}));
  EXPECT_EQ(markers_after_return(c, 6.4), (std::vector<int>{6, 7, 8, 9}));
}

double tilt_after_static_run(bool use_gravity, Eigen::Vector3d* bias_estimate) {
  // A platform at rest for 20 s whose gyro has an unknown 0.01 rad/s bias about x; radar sees nothing.
  PipelineConfig c;
  c.gravity.enabled = use_gravity;
  c.learned_velocity.enabled = false;  // it too observes tilt (through the accelerometer's velocity); gravity alone here
  OdometryPipeline pipe(c);
  const TimeNs dt_imu = 5'000'000, dt_radar = 50'000'000;
  TimeNs t = 0;
  for (int k = 0; k <= 400; ++k) {
    for (TimeNs ti = t - dt_radar + dt_imu; ti <= t; ti += dt_imu) {
      ImuSample s;
      s.t = std::max<TimeNs>(ti, 0);
      s.gyro = Eigen::Vector3d(0.01, 0.0, 0.0);
      s.accel = Eigen::Vector3d(0.0, 0.0, 9.81);
      pipe.feed_imu(s);
    }
    RadarScan scan;
    scan.t = t + 1;
    pipe.feed_radar(scan);
    t += dt_radar;
  }
  pipe.flush();
  *bias_estimate = pipe.filter().state().b_g;
  const Eigen::Vector3d up = pipe.filter().state().q_world_body * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(up.z(), -1.0, 1.0));
}

TEST(Pipeline, GravityUpdateHoldsTheTiltAndFindsTheGyroBias) {
  Eigen::Vector3d b_on, b_off;
  const double tilt_on = tilt_after_static_run(true, &b_on);
  const double tilt_off = tilt_after_static_run(false, &b_off);
  EXPECT_GT(tilt_off, 0.15);            // 0.01 rad/s over 20 s, nothing to stop it
  EXPECT_LT(tilt_on, deg_to_rad(0.5));  // held by gravity
  EXPECT_NEAR(b_on.x(), 0.01, 0.002);   // and the bias that caused it is estimated
}

}  // namespace
}  // namespace mrio
