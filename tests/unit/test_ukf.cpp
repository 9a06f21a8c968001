#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/geometry.hpp"
#include "estimator/motion_model.hpp"
#include "estimator/ukf.hpp"

namespace mrio {
namespace {

TEST(Manifold, BoxplusBoxminusAreInverse) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.5);
  NavState x;
  x.p_world = {1, 2, 3};
  x.q_world_body = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0.3, -0.2, 1.0)));
  for (int i = 0; i < 100; ++i) {
    StateVec d(12);
    for (int k = 0; k < 12; ++k) d[k] = n(rng);
    EXPECT_LT((boxminus(boxplus(x, d), x) - d).norm(), 1e-9);
  }
}

TEST(Manifold, MeanOfRotationsIsNotALinearQuaternionAverage) {
  // Rotations of +-170 deg about z: their mean is 180 deg, where a linear quaternion average degenerates.
  NavState a, b;
  a.q_world_body = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0, 0, deg_to_rad(170))));
  b.q_world_body = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0, 0, -deg_to_rad(170))));
  const NavState m = weighted_mean({a, b}, {0.5, 0.5}, a);
  EXPECT_NEAR(rotation_angle(m.q_world_body.toRotationMatrix()), M_PI, 1e-9);
}

// Truth for the filter tests: constant-velocity motion with white acceleration and a constant turn rate,
// gyro with white noise and a constant bias, noisy pose measurements. Same noise model as the filter's.
struct Truth {
  double dt = 0.05, q_a = 0.2, sigma_g = 2e-3, q_bg = 1e-5;
  double sigma_p = 0.02, sigma_r = 0.01;
  Eigen::Vector3d omega{0.02, -0.01, 0.3}, bias{0.01, -0.02, 0.015};
};

StateCov process_noise(const Truth& t) {
  StateVec q(12);
  q << Eigen::Vector3d::Constant(1e-10), Eigen::Vector3d::Constant(t.sigma_g * t.sigma_g * t.dt),
      Eigen::Vector3d::Constant(t.q_a * t.q_a * t.dt), Eigen::Vector3d::Constant(t.q_bg * t.q_bg * t.dt);
  return q.asDiagonal();
}

Matrix6d measurement_noise(const Truth& t) {
  Vector6d r;
  r << Eigen::Vector3d::Constant(t.sigma_p * t.sigma_p), Eigen::Vector3d::Constant(t.sigma_r * t.sigma_r);
  return r.asDiagonal();
}

// Runs one seeded trajectory; returns the NEES of the full state at each of `checkpoints` steps.
std::vector<double> run_filter(const Truth& T, unsigned seed, int steps, const std::vector<int>& checkpoints,
                               NavState* final_truth = nullptr, NavState* final_est = nullptr) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  // An explicit return type: returning the Eigen expression itself would dangle.
  auto vec3 = [&](double s) -> Eigen::Vector3d { return Eigen::Vector3d(n(rng), n(rng), n(rng)) * s; };
  NavState truth;
  truth.v_world = {0.5, 0.1, 0.0};
  truth.b_g = T.bias;
  StateVec sig(12);
  sig << Eigen::Vector3d::Constant(0.01), Eigen::Vector3d::Constant(0.01), Eigen::Vector3d::Constant(0.1),
      Eigen::Vector3d::Constant(0.02);
  StateVec d0(12);
  for (int k = 0; k < 12; ++k) d0[k] = sig[k] * n(rng);
  Ukf ukf;
  ukf.reset(boxplus(truth, d0), sig.cwiseAbs2().asDiagonal());  // the initial error matches P0
  const ConstantVelocityModel cv;
  std::vector<double> nees;
  const TimeNs dt_ns = static_cast<TimeNs>(T.dt * 1e9);
  for (int k = 1; k <= steps; ++k) {
    // Truth step (bias constant: the filter's random walk is tiny).
    BodyImu gyro;
    gyro.t = (k - 1) * dt_ns;
    gyro.gyro = T.omega + T.bias + vec3(T.sigma_g / std::sqrt(T.dt));
    truth.p_world += truth.v_world * T.dt;
    truth.q_world_body = (truth.q_world_body * Eigen::Quaterniond(so3_exp(T.omega * T.dt))).normalized();
    truth.v_world += vec3(T.q_a * std::sqrt(T.dt));
    // Filter.
    const std::vector<BodyImu> imu = {gyro};
    ukf.predict([&](const NavState& x) { return cv.propagate(x, imu, (k - 1) * dt_ns, k * dt_ns); }, process_noise(T));
    Eigen::Isometry3d z = truth.T_world_body();
    z.translation() += vec3(T.sigma_p);
    z.linear() = z.linear() * so3_exp(vec3(T.sigma_r));
    const UpdateResult u = ukf.update_pose(z, measurement_noise(T));
    EXPECT_TRUE(u.accepted || u.mahalanobis2 > 0);  // a consistent filter rejects ~0.1% of updates
    if (std::find(checkpoints.begin(), checkpoints.end(), k) != checkpoints.end()) {
      const StateVec e = boxminus(truth, ukf.state());
      nees.push_back(e.dot(ukf.covariance().ldlt().solve(e)));
    }
  }
  if (final_truth) *final_truth = truth;
  if (final_est) *final_est = ukf.state();
  return nees;
}

TEST(MotionModel, VelocityFromTheAccelerometerFollowsTheWorldAcceleration) {
  // A body yawing at 0.5 rad/s (its gyro biased by 0.01 rad/s about x, known to the state) under a constant world
  // acceleration: the accelerometer reads R^T (a - g); integrated, v0 + a T comes back.
  const Eigen::Vector3d a_world(0.3, -0.2, 0.1), g(0.0, 0.0, -9.81), bias(0.01, 0.0, 0.0);
  const double w = 0.5;
  NavState x;
  x.v_world = Eigen::Vector3d(0.4, 0.1, 0.0);
  x.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  x.b_g = bias;
  std::vector<BodyImu> imu;
  const TimeNs dt = 5'000'000;
  for (TimeNs t = 0; t <= 1'000'000'000; t += dt) {
    BodyImu s;
    s.t = t;
    // Each sample holds for its 5 ms: take the rotation at the middle of that interval.
    const double tm = (static_cast<double>(t) + 0.5 * static_cast<double>(dt)) * 1e-9;
    const Eigen::Quaterniond q =
        x.q_world_body * Eigen::Quaterniond(Eigen::AngleAxisd(w * tm, Eigen::Vector3d::UnitZ()));
    s.accel = q.conjugate() * (a_world - g);
    s.gyro = Eigen::Vector3d(0.0, 0.0, w) + bias;
    imu.push_back(s);
  }
  const Eigen::Vector3d v = integrate_velocity(x, imu, 0, 1'000'000'000, 9.81);
  EXPECT_LT((v - (x.v_world + a_world * 1.0)).norm(), 2e-3) << v.transpose();
  // The gyro bias matters: ignoring it tilts the body, and gravity leaks in (9.81 x 0.005 rad on average).
  NavState unbiased = x;
  unbiased.b_g.setZero();
  EXPECT_GT((integrate_velocity(unbiased, imu, 0, 1'000'000'000, 9.81) - v).norm(), 0.02);
}

TEST(Ukf, RecoversVelocityAndGyroBiasOfAClosedFormMotion) {
  // GIVEN constant velocity and turn rate, a biased gyro and noisy pose fixes
  Truth T;
  T.q_a = 1e-3;  // nearly constant velocity
  NavState truth, est;
  run_filter(T, 7, 600, {}, &truth, &est);
  // THEN the filter converges on the true velocity and gyro bias (which no sensor measures directly)
  EXPECT_LT((est.v_world - truth.v_world).norm(), 0.02);
  EXPECT_LT((est.b_g - truth.b_g).norm(), 2e-3);
  EXPECT_LT((est.p_world - truth.p_world).norm(), 0.03);
  EXPECT_LT(rotation_angle(est.q_world_body.toRotationMatrix().transpose() * truth.q_world_body.toRotationMatrix()),
            0.02);
}

TEST(Ukf, NeesStaysWithinItsChiSquareBoundsOverMonteCarloRuns) {
  // Average NEES over N runs times N is chi^2 with N * 12 dof; the 99% interval for N = 40 (480 dof) is
  // about [402, 563], i.e. [10.0, 14.1] for the average.
  const Truth T;
  const int runs = 40;
  const std::vector<int> checkpoints = {20, 60, 120, 200};
  std::vector<double> sum(checkpoints.size(), 0.0);
  for (int r = 0; r < runs; ++r) {
    const auto nees = run_filter(T, 1000 + static_cast<unsigned>(r), 200, checkpoints);
    for (std::size_t i = 0; i < nees.size(); ++i) sum[i] += nees[i];
  }
  for (std::size_t i = 0; i < checkpoints.size(); ++i) {
    const double mean = sum[i] / runs;
    std::printf("NEES at step %d: %.2f (expected 12)\n", checkpoints[i], mean);
    EXPECT_GT(mean, 10.0) << "step " << checkpoints[i];
    EXPECT_LT(mean, 14.1) << "step " << checkpoints[i];
  }
}

TEST(Ukf, RejectsAnOutlierPoseAndNonFiniteInput) {
  Ukf ukf;
  StateCov P = StateCov::Identity(12, 12) * 1e-4;
  ukf.reset(NavState{}, P);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(5, 0, 0);
  const Matrix6d R = Matrix6d::Identity() * 1e-4;
  EXPECT_FALSE(ukf.update_pose(far, R).accepted);
  EXPECT_LT(ukf.state().p_world.norm(), 1e-12);
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::nan("");
  EXPECT_FALSE(ukf.update_pose(nan, R).accepted);
  Eigen::Isometry3d near = Eigen::Isometry3d::Identity();
  near.translation() = Eigen::Vector3d(0.01, 0, 0);
  EXPECT_TRUE(ukf.update_pose(near, R).accepted);
  EXPECT_NEAR(ukf.state().p_world.x(), 0.005, 1e-4);  // equal weights: halfway
}

}  // namespace
}  // namespace mrio
