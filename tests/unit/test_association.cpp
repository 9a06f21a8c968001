#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "estimator/association.hpp"
#include "estimator/geometry.hpp"
#include "estimator/hungarian.hpp"
#include "tests/unit/draw.hpp"

namespace mrio {
namespace {

// Brute force over all injective maps of the smaller side into the larger.
double brute_force_min(const Eigen::MatrixXd& c) {
  const bool t = c.rows() > c.cols();
  const Eigen::MatrixXd m = t ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(static_cast<std::size_t>(m.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = 1e300;
  do {
    double s = 0;
    for (int i = 0; i < m.rows(); ++i) s += m(i, cols[static_cast<std::size_t>(i)]);
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(Hungarian, MatchesBruteForceOnRandomRectangularMatrices) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::uniform_int_distribution<int> size(1, 6);
  for (int trial = 0; trial < 300; ++trial) {
    const int r = size(rng), c = size(rng);
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = trial % 3 == 0 ? std::floor(u(rng)) : u(rng);  // ties too
    const std::vector<int> a = solve_assignment(m);
    ASSERT_EQ(a.size(), static_cast<std::size_t>(r));
    double total = 0;
    std::vector<int> used;
    for (int i = 0; i < r; ++i) {
      if (a[static_cast<std::size_t>(i)] < 0) continue;
      total += m(i, a[static_cast<std::size_t>(i)]);
      used.push_back(a[static_cast<std::size_t>(i)]);
    }
    EXPECT_EQ(used.size(), static_cast<std::size_t>(std::min(r, c)));
    std::sort(used.begin(), used.end());
    EXPECT_EQ(std::unique(used.begin(), used.end()), used.end()) << "a column used twice";
    EXPECT_NEAR(total, brute_force_min(m), 1e-9) << "trial " << trial;
  }
}

TEST(Hungarian, EmptyInputs) {
  EXPECT_TRUE(solve_assignment(Eigen::MatrixXd(0, 0)).empty());
  EXPECT_EQ(solve_assignment(Eigen::MatrixXd(3, 0)), std::vector<int>(3, -1));
  EXPECT_TRUE(solve_assignment(Eigen::MatrixXd(0, 4)).empty());
}

RadarScan scan_of(const std::vector<Eigen::Vector3d>& pts, double snr = 20.0) {
  RadarScan s;
  for (const auto& p : pts) {
    RadarDetection d;
    d.p_radar = p;
    d.snr_db = snr;
    s.detections.push_back(d);
  }
  return s;
}

TEST(Association, RecoversTheTrueCorrespondencesOfAMovedScan) {
  // GIVEN static points, the radar moving 5 cm forward between scans, the current scan shuffled
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> x(1.0, 8.0), y(-4.0, 4.0), z(-0.5, 0.5);
  std::vector<Eigen::Vector3d> prev;
  while (prev.size() < 30) {
    const Eigen::Vector3d p = test::draw_zyx(x, y, z, rng);
    bool far = true;
    for (const auto& q : prev) far &= (q - p).norm() > 0.5;
    if (far) prev.push_back(p);
  }
  std::vector<int> perm(prev.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<Eigen::Vector3d> curr(prev.size());
  for (std::size_t k = 0; k < prev.size(); ++k)
    curr[static_cast<std::size_t>(perm[k])] = prev[k] - Eigen::Vector3d(0.05, 0, 0);
  AssociationConfig c;
  c.use_predicted_motion = false;
  // WHEN associated with the paper's policy
  const AssociationResult r = associate_scans(scan_of(prev), scan_of(curr), c);
  // THEN every point is matched to its own moved copy
  ASSERT_EQ(r.matches.size(), prev.size());
  for (const auto& m : r.matches) EXPECT_EQ(m.current, perm[static_cast<std::size_t>(m.previous)]);
}

TEST(Association, PolicyGatesRejectWhatTheyShould) {
  const RadarScan prev = scan_of({{5, 0, 0}});
  AssociationConfig c;
  c.use_predicted_motion = false;
  // moving away (x grows) is the wrong sign for forward motion
  EXPECT_TRUE(associate_scans(prev, scan_of({{5.1, 0, 0}}), c).matches.empty());
  c.forward_only = false;
  EXPECT_EQ(associate_scans(prev, scan_of({{5.1, 0, 0}}), c).matches.size(), 1u);
  // too far laterally
  EXPECT_TRUE(associate_scans(prev, scan_of({{5.0, 0.35, 0}}), c).matches.empty());
  // too far overall (MaxValue)
  c.max_lateral_m2 = 1.0;
  c.max_value_m2 = 0.01;
  EXPECT_TRUE(associate_scans(prev, scan_of({{5.0, 0.15, 0}}), c).matches.empty());
  // too weak
  c.max_value_m2 = 1.0;
  EXPECT_TRUE(associate_scans(prev, scan_of({{5.0, 0.05, 0}}, 5.0), c).matches.empty());
  // below the score threshold: 1 / (1 + 0.3^2) = 0.917 < 0.95
  c.d_tau = 0.95;
  c.forward_only = false;
  EXPECT_TRUE(associate_scans(prev, scan_of({{5.0, 0.3, 0}}), c).matches.empty());
  EXPECT_TRUE(associate_scans(RadarScan{}, prev, c).matches.empty());
}

TEST(Association, WidenedGatesLetThroughWhatTheDefaultsReject) {
  const RadarScan prev = scan_of({{5, 0, 0}});
  const AssociationConfig c;
  const AssociationConfig wide = c.with_gates_widened(2.0);
  EXPECT_DOUBLE_EQ(wide.max_value_m2, 4.0 * c.max_value_m2);
  EXPECT_DOUBLE_EQ(wide.max_lateral_m2, 4.0 * c.max_lateral_m2);
  EXPECT_DOUBLE_EQ(wide.forward_margin_m, 2.0 * c.forward_margin_m);
  EXPECT_EQ(wide.d_tau, c.d_tau);  // the score threshold is no distance gate
  // 0.6 m above: past MaxValue (0.5 m), inside it twice as wide
  EXPECT_TRUE(associate_scans(prev, scan_of({{5, 0, 0.6}}), c).matches.empty());
  EXPECT_EQ(associate_scans(prev, scan_of({{5, 0, 0.6}}), wide).matches.size(), 1u);
  // 8 cm along the axis: past the forward margin (5 cm), inside it twice as wide
  EXPECT_TRUE(associate_scans(prev, scan_of({{4.92, 0, 0}}), c).matches.empty());
  EXPECT_EQ(associate_scans(prev, scan_of({{4.92, 0, 0}}), wide).matches.size(), 1u);
}

TEST(Association, PredictedMotionKeepsMatchesThroughATurn) {
  // GIVEN a 20 deg turn between scans: points swing sideways by up to ~1.7 m
  std::vector<Eigen::Vector3d> prev = {{5, 0, 0}, {4, 2, 0}, {6, -2, 0.2}, {3, -1, 0}};
  Eigen::Isometry3d T_curr_prev = Eigen::Isometry3d::Identity();
  T_curr_prev.linear() = so3_exp(Eigen::Vector3d(0, 0, -deg_to_rad(20)));
  std::vector<Eigen::Vector3d> curr;
  for (const auto& p : prev) curr.push_back(T_curr_prev * p);
  AssociationConfig c;
  c.use_predicted_motion = false;
  EXPECT_LT(associate_scans(scan_of(prev), scan_of(curr), c).matches.size(), 2u);
  c.use_predicted_motion = true;
  EXPECT_EQ(associate_scans(scan_of(prev), scan_of(curr), c, T_curr_prev).matches.size(), prev.size());
}

}  // namespace
}  // namespace mrio
