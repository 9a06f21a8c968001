#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/error.hpp"
#include "estimator/evaluation.hpp"
#include "estimator/geometry.hpp"
#include "tests/unit/draw.hpp"

namespace mrio {
namespace {

// A smooth 3D reference path: a lissajous loop with yaw following the tangent, sampled at 20 Hz.
Trajectory reference_path(int n = 400, TimeNs t0 = 0) {
  Trajectory traj;
  for (int i = 0; i < n; ++i) {
    const double s = 0.05 * i;
    StampedPose p;
    p.t = t0 + static_cast<TimeNs>(i) * 50'000'000LL;
    p.p_world = Eigen::Vector3d(3.0 * std::sin(0.3 * s), 2.0 * std::sin(0.6 * s), 0.3 * std::sin(0.2 * s));
    p.q_world_body = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0.05 * std::sin(s), 0.03 * std::cos(s), 0.4 * s)));
    traj.push_back(p);
  }
  return traj;
}

// Applies estimate = T * reference (each pose left-multiplied), optionally scaling positions first.
Trajectory transformed(const Trajectory& ref, const Eigen::Isometry3d& T, double scale = 1.0) {
  Trajectory out;
  for (const auto& p : ref) {
    Eigen::Isometry3d P = p.T_world_body();
    P.translation() *= scale;
    out.push_back(StampedPose::from_isometry(p.t, T * P));
  }
  return out;
}

Eigen::Isometry3d some_transform() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = so3_exp(Eigen::Vector3d(0.3, -0.7, 1.9));
  T.translation() = Eigen::Vector3d(4.0, -2.5, 1.25);
  return T;
}

TEST(Stats, MatchesHandComputedValues) {
  const ErrorStats s = compute_stats({3.0, 1.0, 4.0, 1.0, 5.0, 9.0});
  EXPECT_EQ(s.count, 6u);
  EXPECT_DOUBLE_EQ(s.mean, 23.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.median, 3.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(133.0 / 6.0));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(133.0 / 6.0 - (23.0 / 6.0) * (23.0 / 6.0)));  // population std
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 9.0);
  EXPECT_DOUBLE_EQ(compute_stats({2.0, 7.0, 1.0}).median, 2.0);
  EXPECT_EQ(compute_stats({}).count, 0u);
}

TEST(Umeyama, RecoversAKnownRigidTransform) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 2.0);
  Eigen::Matrix3Xd x(3, 30);
  for (int i = 0; i < 30; ++i) x.col(i) = test::draw_zyx(n, n, n, rng);
  const Eigen::Isometry3d T = some_transform();
  const Eigen::Matrix3Xd y = (T.linear() * x).colwise() + T.translation();
  const AlignmentResult a = umeyama_alignment(x, y, false);
  EXPECT_LT((a.R - T.linear()).norm(), 1e-12);
  EXPECT_LT((a.t - T.translation()).norm(), 1e-12);
  EXPECT_EQ(a.scale, 1.0);
}

TEST(Umeyama, RecoversScaleWithSim3) {
  std::mt19937 rng(12);
  std::normal_distribution<double> n(0.0, 2.0);
  Eigen::Matrix3Xd x(3, 20);
  for (int i = 0; i < 20; ++i) x.col(i) = test::draw_zyx(n, n, n, rng);
  const Eigen::Isometry3d T = some_transform();
  const Eigen::Matrix3Xd y = ((2.5 * T.linear()) * x).colwise() + T.translation();
  const AlignmentResult a = umeyama_alignment(x, y, true);
  EXPECT_NEAR(a.scale, 2.5, 1e-12);
  EXPECT_LT((a.R - T.linear()).norm(), 1e-12);
  EXPECT_LT((a.t - T.translation()).norm(), 1e-11);
}

TEST(Umeyama, NeverReturnsAReflection) {
  // Points related by a mirror: the best proper rotation must still have det +1 (Umeyama's S matrix).
  Eigen::Matrix3Xd x(3, 4), y(3, 4);
  x << 1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1;
  y = x;
  y.row(2) *= -1.0;
  const AlignmentResult a = umeyama_alignment(x, y, false);
  EXPECT_NEAR(a.R.determinant(), 1.0, 1e-12);
}

TEST(Umeyama, RejectsTooFewPoints) {
  EXPECT_THROW(umeyama_alignment(Eigen::Matrix3Xd::Zero(3, 2), Eigen::Matrix3Xd::Zero(3, 2), false), Error);
  EXPECT_THROW(umeyama_alignment(Eigen::Matrix3Xd::Zero(3, 3), Eigen::Matrix3Xd::Zero(3, 4), false), Error);
}

TEST(Evaluate, PureOffsetGivesTheOffsetWithoutAlignmentAndZeroWithIt) {
  const Trajectory ref = reference_path();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, -0.4, 0.0);  // |offset| = 0.5 m
  const Trajectory est = transformed(ref, T);
  EvalConfig c;
  c.alignment = Alignment::kNone;
  const EvalResult none = evaluate(ref, est, c);
  EXPECT_EQ(none.matched, ref.size());
  for (double v : {none.ate_trans_m.rmse, none.ate_trans_m.mean, none.ate_trans_m.median, none.ate_trans_m.min,
                   none.ate_trans_m.max}) {
    EXPECT_NEAR(v, 0.5, 1e-12);
  }
  EXPECT_NEAR(none.ate_trans_m.std, 0.0, 1e-12);
  EXPECT_NEAR(none.ate_rot_deg.max, 0.0, 1e-9);
  EXPECT_NEAR(none.ate_vertical_m.max, 0.0, 1e-12);  // a level offset has no height part
  // A vertical offset is all height: the vertical error is the translational one
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0.0, 0.0, 0.2);
  const EvalResult lifted = evaluate(ref, transformed(ref, up), c);
  EXPECT_NEAR(lifted.ate_vertical_m.rmse, 0.2, 1e-12);
  EXPECT_NEAR(lifted.ate_vertical_m.rmse, lifted.ate_trans_m.rmse, 1e-12);
  for (Alignment a : {Alignment::kOrigin, Alignment::kSE3, Alignment::kSim3}) {
    c.alignment = a;
    const EvalResult r = evaluate(ref, est, c);
    EXPECT_NEAR(r.ate_trans_m.max, 0.0, 1e-9) << to_string(a);
    EXPECT_NEAR(r.ate_rot_deg.max, 0.0, 1e-6) << to_string(a);
  }
}

TEST(Evaluate, PureRotationOfTheWorldGivesItsAngleAndLeverArm) {
  // GIVEN the estimate is the reference rotated by 10 deg about world z through the origin
  const Trajectory ref = reference_path();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double angle = deg_to_rad(10.0);
  T.linear() = so3_exp(Eigen::Vector3d(0, 0, angle));
  const Trajectory est = transformed(ref, T);
  EvalConfig c;
  c.alignment = Alignment::kNone;
  const EvalResult r = evaluate(ref, est, c);
  // THEN every rotational error is exactly 10 deg, and each translational error is the chord 2 rho sin(a/2)
  EXPECT_NEAR(r.ate_rot_deg.min, 10.0, 1e-9);
  EXPECT_NEAR(r.ate_rot_deg.max, 10.0, 1e-9);
  double sum_sq = 0.0;
  for (const auto& p : ref) {
    const double rho = p.p_world.head<2>().norm();
    sum_sq += std::pow(2.0 * rho * std::sin(angle / 2.0), 2);
  }
  EXPECT_NEAR(r.ate_trans_m.rmse, std::sqrt(sum_sq / static_cast<double>(ref.size())), 1e-12);
  // AND SE(3) alignment undoes it entirely
  c.alignment = Alignment::kSE3;
  const EvalResult aligned = evaluate(ref, est, c);
  EXPECT_LT(aligned.ate_trans_m.max, 1e-9);
  EXPECT_LT(aligned.ate_rot_deg.max, 1e-6);
  EXPECT_LT((aligned.T_ref_est.R - T.linear().transpose()).norm(), 1e-12);
}

TEST(Evaluate, KnownNoiseGivesItsStatistics) {
  // GIVEN isotropic Gaussian position noise of sigma per axis, the translational error follows a Maxwell
  // distribution: rmse = sigma sqrt(3), mean = 2 sigma sqrt(2 / pi).
  const Trajectory ref = reference_path(20000);
  std::mt19937 rng(5);
  const double sigma = 0.02;
  std::normal_distribution<double> n(0.0, sigma);
  Trajectory est;
  for (const auto& p : ref) {
    StampedPose q = p;
    q.p_world += test::draw_zyx(n, n, n, rng);
    est.push_back(q);
  }
  EvalConfig c;
  c.alignment = Alignment::kNone;
  const EvalResult r = evaluate(ref, est, c);
  EXPECT_NEAR(r.ate_trans_m.rmse, sigma * std::sqrt(3.0), 0.02 * sigma);
  EXPECT_NEAR(r.ate_trans_m.mean, 2.0 * sigma * std::sqrt(2.0 / M_PI), 0.02 * sigma);
  EXPECT_NEAR(r.ate_rot_deg.max, 0.0, 1e-9);
}

TEST(Evaluate, Sim3RecoversScaleOfAScaledEstimate) {
  const Trajectory ref = reference_path();
  const Trajectory est = transformed(ref, some_transform(), 0.6);
  EvalConfig c;
  c.alignment = Alignment::kSim3;
  const EvalResult r = evaluate(ref, est, c);
  EXPECT_NEAR(r.T_ref_est.scale, 1.0 / 0.6, 1e-10);
  EXPECT_LT(r.ate_trans_m.max, 1e-9);
  c.alignment = Alignment::kSE3;
  EXPECT_GT(evaluate(ref, est, c).ate_trans_m.rmse, 0.1);  // without scale the shrink stays visible
}

TEST(Evaluate, OriginAlignmentPinsTheFirstPose) {
  const Trajectory ref = reference_path();
  Trajectory est;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    Eigen::Isometry3d P = ref[i].T_world_body();
    P.translation() += Eigen::Vector3d(0.001 * static_cast<double>(i), 0, 0);  // linear drift along x
    est.push_back(StampedPose::from_isometry(ref[i].t, some_transform() * P));
  }
  EvalConfig c;
  c.alignment = Alignment::kOrigin;
  const EvalResult r = evaluate(ref, est, c);
  EXPECT_NEAR(r.trans_errors_m.front(), 0.0, 1e-9);
  EXPECT_NEAR(r.ate_trans_m.max, 0.001 * static_cast<double>(ref.size() - 1), 1e-3 * 0.05 + 1e-9);
}

TEST(Associate, FollowsEvoNearestNeighbourRules) {
  // Reference at 0, 100, 200 ms; estimate offset by 4 ms plus one far sample; max dt 10 ms.
  Trajectory ref, est;
  for (TimeNs t : {0LL, 100'000'000LL, 200'000'000LL}) {
    StampedPose p;
    p.t = t;
    ref.push_back(p);
  }
  for (TimeNs t : {4'000'000LL, 104'000'000LL, 150'000'000LL, 230'000'000LL}) {
    StampedPose p;
    p.t = t;
    est.push_back(p);
  }
  // The estimate is longer: each reference pose takes its nearest estimate pose.
  const auto pairs = associate(ref, est, 10'000'000LL);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(std::size_t{0}, std::size_t{0}));
  EXPECT_EQ(pairs[1], std::make_pair(std::size_t{1}, std::size_t{1}));
  // A tie goes to the earlier pose, as numpy's argmin does.
  Trajectory a, b;
  for (TimeNs t : {0LL, 10LL}) {
    StampedPose p;
    p.t = t;
    a.push_back(p);
  }
  StampedPose mid;
  mid.t = 5;
  b.push_back(mid);
  const auto tie = associate(a, b, 10);
  ASSERT_EQ(tie.size(), 1u);
  EXPECT_EQ(tie[0].first, 0u);
}

TEST(Evaluate, NoMatchIsAnError) {
  const Trajectory ref = reference_path(10, 0);
  const Trajectory est = reference_path(10, 100 * kNsPerSecond);
  EXPECT_THROW(evaluate(ref, est), Error);
}

TEST(Rpe, ScaleDriftShowsAsPercentOfDistance) {
  // GIVEN an estimate whose positions are 2% too long, the translational RPE is 2% for every segment length
  const Trajectory ref = reference_path(2000);
  const Trajectory est = transformed(ref, Eigen::Isometry3d::Identity(), 1.02);
  EvalConfig c;
  c.alignment = Alignment::kNone;
  c.rpe_segments_m = {1.0, 2.0, 5.0};
  const EvalResult r = evaluate(ref, est, c);
  ASSERT_EQ(r.rpe.size(), 3u);
  for (const auto& seg : r.rpe) {
    EXPECT_GT(seg.trans_pct.count, 100u);
    // The relative translation is 2% of the chord, which is at most the arc: the segment length plus at most
    // one step of the path (< 0.08 m here).
    EXPECT_LE(seg.trans_pct.max, 2.0 * (1.0 + 0.08 / seg.segment_m));
    EXPECT_GT(seg.trans_pct.mean, 1.0);
    EXPECT_NEAR(seg.rot_deg_per_m.max, 0.0, 1e-6);
  }
}

TEST(Rpe, ConstantYawRateErrorShowsAsDegreesPerMetre) {
  // GIVEN a straight line at 1 m/s and an estimate whose heading drifts by a constant rate of 1 deg per metre
  Trajectory ref, est;
  for (int i = 0; i <= 200; ++i) {
    const double x = 0.0625 * i;  // exact in binary, so path sums are exact
    StampedPose p;
    p.t = static_cast<TimeNs>(i) * 50'000'000LL;
    p.p_world = Eigen::Vector3d(x, 0, 0);
    ref.push_back(p);
    StampedPose q = p;
    q.q_world_body = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0, 0, deg_to_rad(1.0) * x)));
    est.push_back(q);
  }
  const RpeResult r = relative_error(
      [&] {
        std::vector<Eigen::Isometry3d> v;
        for (const auto& p : ref) v.push_back(p.T_world_body());
        return v;
      }(),
      [&] {
        std::vector<Eigen::Isometry3d> v;
        for (const auto& p : est) v.push_back(p.T_world_body());
        return v;
      }(),
      2.0);
  EXPECT_EQ(r.trans_pct.count, 169u);  // starts 0..168 have a pose 2 m (32 steps) further along
  EXPECT_NEAR(r.rot_deg_per_m.mean, 1.0, 1e-9);
  EXPECT_NEAR(r.rot_deg_per_m.std, 0.0, 1e-9);
}

TEST(Alignment, NamesRoundTrip) {
  for (Alignment a : {Alignment::kNone, Alignment::kOrigin, Alignment::kOriginYaw, Alignment::kSE3, Alignment::kSim3}) {
    EXPECT_EQ(parse_alignment(to_string(a)), a);
  }
  EXPECT_FALSE(parse_alignment("umeyama"));
  EXPECT_FALSE(parse_alignment("posyaw"));
}

TEST(Alignment, BestYawMaximisesTheTraceAsRpgDefinesIt) {
  // rpg_trajectory_evaluation's get_best_yaw: the theta that maximises trace(Rz(theta) C). Checked against a
  // search over theta, for rotations with tilt (where the yaw of C alone is not the answer).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const auto trace_at = [](const Eigen::Matrix3d& C, double th) {
    return (Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()).toRotationMatrix() * C).trace();
  };
  for (int k = 0; k < 50; ++k) {
    const Eigen::Matrix3d C = so3_exp(Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), u(rng)));
    const double th = best_yaw(C);
    double best = -1e9;
    for (int i = 0; i < 100000; ++i) best = std::max(best, trace_at(C, -M_PI + 2 * M_PI * i / 100000.0));
    EXPECT_GE(trace_at(C, th), best - 1e-9) << k;
  }
  // A pure yaw: C = Rz(a) needs Rz(-a).
  EXPECT_NEAR(best_yaw(so3_exp(Eigen::Vector3d(0, 0, 0.7))), -0.7, 1e-12);
}

TEST(Evaluate, OriginYawKeepsTheEstimatesTiltAndTurnsOnlyItsYaw) {
  // GIVEN an estimate that is the reference in a frame yawed by 40 deg and moved, except that its first attitude
  // is wrong by 1.3 deg of pitch (an estimator whose z axis is gravity, started while the platform swayed)
  const Trajectory ref = reference_path();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = so3_exp(Eigen::Vector3d(0, 0, deg_to_rad(40.0)));
  T.translation() = Eigen::Vector3d(1.0, -2.0, 0.5);
  const Trajectory moved = transformed(ref, T);
  Trajectory est;
  for (std::size_t i = 0; i < moved.size(); ++i) {
    StampedPose p = moved[i];
    if (i == 0) p.q_world_body = p.q_world_body * Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0, deg_to_rad(1.3), 0)));
    est.push_back(p);
  }
  EvalConfig c;
  c.rpe_segments_m.clear();
  // WHEN it is aligned by its first position and yaw
  c.alignment = Alignment::kOriginYaw;
  const EvalResult yaw = evaluate(ref, est, c);
  // THEN the positions fit exactly (the pitch error shows only as the first pose's rotational error), and the
  // alignment is the frame's inverse: a turn about z alone
  EXPECT_NEAR(yaw.ate_trans_m.max, 0.0, 1e-9);
  EXPECT_NEAR(yaw.ate_rot_deg.max, 1.3, 1e-6);
  EXPECT_NEAR(yaw.T_ref_est.R(2, 2), 1.0, 1e-12);
  EXPECT_TRUE(yaw.T_ref_est.R.isApprox(T.linear().transpose(), 1e-3));
  // AND the full first-pose alignment tilts the whole path by the pitch error: height error grows along it
  c.alignment = Alignment::kOrigin;
  const EvalResult origin = evaluate(ref, est, c);
  EXPECT_GT(origin.ate_vertical_m.max, 0.02);
  EXPECT_GT(origin.ate_vertical_m.rmse, 0.5 * origin.ate_trans_m.rmse);
}

}  // namespace
}  // namespace mrio
