#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "estimator/error.hpp"
#include "estimator/geometry.hpp"
#include "estimator/health.hpp"
#include "estimator/motion_model.hpp"
#include "estimator/propagator.hpp"
#include "estimator/ukf.hpp"
#include "tests/unit/draw.hpp"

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
  auto vec3 = [&](double s) -> Eigen::Vector3d { return test::draw_zyx(n, n, n, rng) * s; };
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

TEST(MotionModel, AnImuOffTheBodyOriginSensesItsOwnPointAndTheOriginComesBack) {
  // GIVEN a body whose origin stands still while it spins up about the world's z (yaw 0.5 t + t^2) and rocks
  // about its own x (roll 0.27 sin 3t), with the IMU 10 cm ahead and 5 cm up: the accelerometer reads the
  // specific force of its own point, alpha x r + omega x (omega x r) - R^T g (body frame)
  const Eigen::Vector3d r(0.1, 0.0, 0.05), g(0.0, 0.0, -9.81);
  const auto attitude = [](double t) -> Eigen::Quaterniond {
    return Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * t + t * t, Eigen::Vector3d::UnitZ())) *
           Eigen::Quaterniond(Eigen::AngleAxisd(0.8 / 3.0 * std::sin(3.0 * t), Eigen::Vector3d::UnitX()));
  };
  const auto rate =
      [](double t) -> Eigen::Vector3d {  // R^T dR/dt: the roll rate, plus the yaw rate seen through the roll
    return Eigen::Vector3d(0.8 * std::cos(3.0 * t), 0.0, 0.0) +
           Eigen::AngleAxisd(-0.8 / 3.0 * std::sin(3.0 * t), Eigen::Vector3d::UnitX()) *
               Eigen::Vector3d(0.0, 0.0, 0.5 + 2.0 * t);
  };
  std::vector<BodyImu> imu;
  const TimeNs dt = 1'000'000;  // 1 kHz: the held samples' own integration error stays under a mm/s
  for (TimeNs t = 0; t <= 1'000'000'000; t += dt) {
    const double tm = (static_cast<double>(t) + 0.5 * static_cast<double>(dt)) * 1e-9;  // each sample holds 1 ms
    const Eigen::Vector3d w = rate(tm), wdot = (rate(tm + 1e-6) - rate(tm - 1e-6)) / 2e-6;
    BodyImu s;
    s.t = t;
    s.gyro = w;
    s.accel = wdot.cross(r) + w.cross(w.cross(r)) - attitude(tm).conjugate() * g;
    imu.push_back(s);
  }
  NavState x;
  x.q_world_body = attitude(0.0);
  // WHEN the accelerometer is integrated knowing where the IMU sits
  // THEN the origin's velocity stays zero, and so do the strapdown model's velocity and position
  EXPECT_LT(integrate_velocity(x, imu, 0, 1'000'000'000, 9.81, r).norm(), 2e-3);
  const NavState y = ImuIntegrationModel(9.81, r).propagate(x, imu, 0, 1'000'000'000);
  EXPECT_LT(y.v_world.norm(), 2e-3) << y.v_world.transpose();
  EXPECT_LT(y.p_world.norm(), 2e-3) << y.p_world.transpose();
  // AND an interval's mean specific force is gravity's alone
  const auto mean_force = [&](const Eigen::Vector3d& lever) {
    Propagator prop(std::make_unique<ConstantVelocityModel>(), FilterNoiseConfig{}, StateConfig{}, true, 9.81, lever);
    for (const BodyImu& s : imu) prop.insert(s);
    return prop.mean(400'000'000, 450'000'000).accel;
  };
  Eigen::Vector3d gravity_only = Eigen::Vector3d::Zero();
  for (TimeNs t = 400'000'000; t <= 450'000'000; t += dt)
    gravity_only -= attitude((static_cast<double>(t) + 0.5 * static_cast<double>(dt)) * 1e-9).conjugate() * g / 51.0;
  EXPECT_LT((mean_force(r) - gravity_only).norm(), 0.01) << mean_force(r).transpose();
  // AND ignoring the lever arm, the IMU's point's motion shows up as the origin's
  EXPECT_GT(integrate_velocity(x, imu, 0, 1'000'000'000, 9.81).norm(), 0.1);
  EXPECT_GT((mean_force(Eigen::Vector3d::Zero()) - gravity_only).norm(), 0.1);
}

TEST(MotionModel, TheKeptGyroIncrementsFollowTheirInputs) {
  // GIVEN 20 ms of 200 Hz gyro samples and a second stream that differs from it in one sample
  std::vector<BodyImu> imu;
  for (int k = 0; k < 6; ++k) {
    BodyImu s;
    s.t = k * 5'000'000;
    s.gyro = Eigen::Vector3d(0.1 * k, -0.3, 0.7 + 0.05 * k);
    imu.push_back(s);
  }
  std::vector<BodyImu> other = imu;
  other[2].gyro.y() += 1e-9;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()));
  const Eigen::Vector3d b(0.01, 0.0, -0.02);
  // The integral by its own definition: q prod exp((omega_k - b) dt_k) over the samples held forward.
  auto by_definition = [&](const std::vector<BodyImu>& s, const Eigen::Vector3d& bg, TimeNs t0, TimeNs t1) {
    Eigen::Quaterniond out = q;
    for (std::size_t k = 0; k < s.size(); ++k) {
      const TimeNs a = std::max(t0, s[k].t), e = std::min(t1, k + 1 < s.size() ? s[k + 1].t : t1);
      if (e > a) out = out * Eigen::Quaterniond(so3_exp((s[k].gyro - bg) * ns_to_seconds(e - a)));
    }
    return out.normalized();
  };
  // WHEN the same interval is integrated again and again, alternating streams and biases (the sigma points' way)
  for (int round = 0; round < 3; ++round)
    for (const auto* s : {&imu, &other})
      for (const Eigen::Vector3d& bg : {b, Eigen::Vector3d(b + Eigen::Vector3d(1e-6, 0.0, 0.0)), b})
        for (const auto& [t0, t1] : {std::pair<TimeNs, TimeNs>{2'000'000, 23'000'000}, {0, 20'000'000}}) {
          // THEN each is its inputs' own integral, to the bit, whatever was integrated before it
          const Eigen::Quaterniond got = integrate_gyro(q, bg, *s, t0, t1), want = by_definition(*s, bg, t0, t1);
          ASSERT_EQ(got.coeffs(), want.coeffs()) << "round " << round << " from " << t0;
        }
  // AND the one changed sample shows
  EXPECT_NE(integrate_gyro(q, b, imu, 0, 20'000'000).coeffs(), integrate_gyro(q, b, other, 0, 20'000'000).coeffs());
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

// The full filter with the accelerometer bias: the propagator's strapdown (IMU integration, bias-corrected
// gyro and accelerometer) between 20 Hz pose fixes, on a truth integrated from the same noise model the
// filter assumes (white gyro and accelerometer noise at the densities, constant biases). Returns the NEES
// of position and of attitude at the checkpoints.
std::vector<std::pair<double, double>> run_strapdown(unsigned seed, const std::vector<int>& checkpoints,
                                                     NavState* final_truth = nullptr, NavState* final_est = nullptr) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  auto vec3 = [&](double s) -> Eigen::Vector3d { return test::draw_zyx(n, n, n, rng) * s; };
  const double g = 9.81, sg = 2e-3, sa = 0.02, sp = 0.02, sr = 0.01;
  const TimeNs dt_imu = 5'000'000, dt_radar = 50'000'000;
  FilterNoiseConfig nc;
  nc.gyro_noise_density = sg;
  nc.imu_velocity_density = sa;
  nc.gyro_bias_random_walk = 1e-6;
  nc.position_density = 1e-4;
  StateConfig sc;
  sc.accel_bias = true;
  sc.accel_bias_random_walk = 1e-6;
  sc.map_height = false;  // no map here
  const StateLayout L = sc.layout();
  Propagator prop(std::make_unique<ImuIntegrationModel>(g), nc, sc, true, g);
  Ukf ukf(UkfConfig{}, L);
  NavState truth;
  truth.b_g = Eigen::Vector3d(0.004, -0.003, 0.002);
  truth.b_a = Eigen::Vector3d(0.05, -0.04, 0.03);
  StateVec sig(L.dim());
  sig << Eigen::Vector3d::Constant(0.02), Eigen::Vector3d::Constant(0.01), Eigen::Vector3d::Constant(0.05),
      Eigen::Vector3d::Constant(0.005), Eigen::Vector3d::Constant(0.08);
  StateVec d0(L.dim());
  for (int k = 0; k < L.dim(); ++k) d0[k] = sig[k] * n(rng);
  ukf.reset(boxplus(truth, d0, L), sig.cwiseAbs2().asDiagonal());
  std::vector<std::pair<double, double>> nees;
  TimeNs t = 0;
  for (int k = 1; k <= checkpoints.back(); ++k) {
    for (; t < k * dt_radar; t += dt_imu) {
      // A smooth, turning, accelerating motion; each sample holds for its interval, as the filter assumes.
      const double ts = static_cast<double>(t) * 1e-9, dt = static_cast<double>(dt_imu) * 1e-9;
      const Eigen::Vector3d w(0.3 * std::sin(0.7 * ts), 0.2 * std::cos(0.5 * ts), 0.4 * std::sin(0.3 * ts));
      const Eigen::Vector3d a(0.5 * std::cos(0.6 * ts), 0.4 * std::sin(0.9 * ts), 0.2 * std::sin(1.1 * ts));
      BodyImu s;
      s.t = t;
      s.gyro = w + truth.b_g + vec3(sg / std::sqrt(dt));
      s.accel = truth.q_world_body.conjugate() * (a - Eigen::Vector3d(0, 0, -g)) + truth.b_a + vec3(sa / std::sqrt(dt));
      prop.insert(s);
      truth.p_world += truth.v_world * dt + 0.5 * a * dt * dt;
      truth.v_world += a * dt;
      truth.q_world_body = (truth.q_world_body * Eigen::Quaterniond(so3_exp(w * dt))).normalized();
    }
    prop.propagate(ukf, (k - 1) * dt_radar, k * dt_radar, false);
    Eigen::Isometry3d z = truth.T_world_body();
    z.translation() += vec3(sp);
    z.linear() = z.linear() * so3_exp(vec3(sr));
    Matrix6d R = Matrix6d::Zero();
    R.diagonal() << Eigen::Vector3d::Constant(sp * sp), Eigen::Vector3d::Constant(sr * sr);
    ukf.update_pose([](const NavState& x) { return x.T_world_body(); }, z, R, 1e9);
    prop.trim_before(k * dt_radar - kNsPerSecond);
    if (std::find(checkpoints.begin(), checkpoints.end(), k) != checkpoints.end()) {
      const StateVec e = boxminus(truth, ukf.state(), L);
      const Eigen::Vector3d ep = e.segment<3>(0), er = e.segment<3>(3);
      const Eigen::Matrix3d Pp = ukf.covariance().block<3, 3>(0, 0), Pr = ukf.covariance().block<3, 3>(3, 3);
      nees.emplace_back(ep.dot(Pp.ldlt().solve(ep)), er.dot(Pr.ldlt().solve(er)));
    }
  }
  if (final_truth) *final_truth = truth;
  if (final_est) *final_est = ukf.state();
  return nees;
}

TEST(Ukf, StrapdownWithAccelBiasIsConsistentAndFindsTheBiases) {
  // GIVEN 40 seeded runs of 15 s
  const int runs = 40;
  const std::vector<int> checkpoints = {40, 120, 300};
  std::vector<double> sp(checkpoints.size(), 0.0), sr(checkpoints.size(), 0.0);
  double bias_error = 0.0;
  for (int r = 0; r < runs; ++r) {
    NavState truth, est;
    const auto nees = run_strapdown(500 + static_cast<unsigned>(r), checkpoints, &truth, &est);
    for (std::size_t i = 0; i < nees.size(); ++i) {
      sp[i] += nees[i].first;
      sr[i] += nees[i].second;
    }
    bias_error += (est.b_a - truth.b_a).norm() / runs;
  }
  // THEN the position and attitude NEES means lie inside their 99% chi-square intervals (3 dof each)
  const double lo = chi2_quantile(0.005, 3.0 * runs) / runs, hi = chi2_quantile(0.995, 3.0 * runs) / runs;
  for (std::size_t i = 0; i < checkpoints.size(); ++i) {
    std::printf("step %d: NEES position %.2f, attitude %.2f (interval %.2f-%.2f)\n", checkpoints[i], sp[i] / runs,
                sr[i] / runs, lo, hi);
    EXPECT_GT(sp[i] / runs, lo);
    EXPECT_LT(sp[i] / runs, hi);
    EXPECT_GT(sr[i] / runs, lo);
    EXPECT_LT(sr[i] / runs, hi);
  }
  // AND the accelerometer bias (0.07 m/s^2, started 0.08 sigma off) is found
  std::printf("mean accel-bias error %.4f m/s^2\n", bias_error);
  EXPECT_LT(bias_error, 0.02);
}

TEST(Ukf, ForgetDropsOneBlocksKnowledgeAndNothingElse) {
  const StateLayout L(true, false, false);
  StateCov P(L.dim(), L.dim());
  for (int i = 0; i < L.dim(); ++i)
    for (int j = 0; j < L.dim(); ++j) P(i, j) = i == j ? 1.0 + i : 0.1 / (1 + i + j);
  NavState x;
  x.v_world = {1.0, 2.0, 3.0};
  Ukf ukf(UkfConfig{}, L);
  ukf.reset(x, P);
  ukf.forget(StateBlock::kVelocity, 2.0);
  const int o = L.offset(StateBlock::kVelocity);
  for (int i = 0; i < L.dim(); ++i)
    for (int j = 0; j < L.dim(); ++j) {
      const bool row = i >= o && i < o + 3, col = j >= o && j < o + 3;
      const double want = row && col ? (i == j ? 4.0 : 0.0) : (row || col ? 0.0 : P(i, j));
      EXPECT_EQ(ukf.covariance()(i, j), want) << i << "," << j;
    }
  EXPECT_EQ(ukf.state().v_world, x.v_world);
  EXPECT_THROW(ukf.forget(StateBlock::kTimeOffset, 1.0), Error);  // not in this layout
  EXPECT_THROW(ukf.forget(StateBlock::kVelocity, 0.0), Error);
}

TEST(Ukf, AConsideredBlockIsNeverCorrectedAndItsCrossCovarianceFollowsTheJosephForm) {
  // A linear measurement z = p_x + 2 offset of a state whose position and time offset are correlated. Taking
  // the offset into account without correcting it (Schmidt-Kalman) is the Joseph-form update with the offset's
  // rows of the gain zeroed: P+ = (I - K H) P (I - K H)^T + K R K^T. The UKF is exact on a linear model.
  const StateLayout L(false, true, false);
  const int n = L.dim(), ip = L.offset(StateBlock::kPosition), it = L.offset(StateBlock::kTimeOffset);
  StateCov P = StateCov::Identity(n, n) * 0.04;
  P(it, it) = 1e-4;
  P(ip, it) = P(it, ip) = 0.5 * std::sqrt(P(ip, ip) * P(it, it));
  NavState x;
  x.p_world = {1.0, 2.0, 0.5};
  x.time_offset_s = 0.01;
  const auto h = [](const NavState& s) { return Eigen::VectorXd::Constant(1, s.p_world.x() + 2.0 * s.time_offset_s); };
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(1, 1.3);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 0.01);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, n);
  H(0, ip) = 1.0;
  H(0, it) = 2.0;
  const Eigen::MatrixXd S = H * P * H.transpose() + R;
  Eigen::MatrixXd K = P * H.transpose() * S.inverse();
  K(it, 0) = 0.0;
  const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(n, n) - K * H;
  const Eigen::MatrixXd want = IKH * P * IKH.transpose() + K * R * K.transpose();
  const double y = z(0) - h(x)(0);

  Ukf ukf(UkfConfig{}, L);
  ukf.reset(x, P);
  const std::array<StateBlock, 1> consider = {StateBlock::kTimeOffset};
  ASSERT_TRUE(ukf.update_vector(h, z, R, 100.0, consider).accepted);
  EXPECT_EQ(ukf.state().time_offset_s, x.time_offset_s);
  EXPECT_NEAR(ukf.covariance()(it, it), P(it, it), 1e-15);
  EXPECT_NEAR(ukf.state().p_world.x(), x.p_world.x() + K(ip, 0) * y, 1e-9);
  EXPECT_NEAR((ukf.covariance() - want).cwiseAbs().maxCoeff(), 0.0, 1e-9);
  EXPECT_LT(ukf.covariance()(ip, it), P(ip, it));  // the correlation the measurement explained is gone

  // A block the layout lacks is ignored; without the consider list the same update corrects the offset.
  Ukf plain(UkfConfig{}, L);
  plain.reset(x, P);
  const std::array<StateBlock, 2> absent = {StateBlock::kBaroBias, StateBlock::kExtrinsicRotation};
  ASSERT_TRUE(plain.update_vector(h, z, R, 100.0, absent).accepted);
  EXPECT_GT(std::fabs(plain.state().time_offset_s - x.time_offset_s), 1e-4);
  EXPECT_LT(plain.covariance()(it, it), P(it, it));
}

// A propagator (constant velocity unless told) fed a level, still IMU (200 Hz) up to `until`.
Propagator level_still_propagator(const StateConfig& sc, TimeNs until,
                                  std::unique_ptr<MotionModel> model = std::make_unique<ConstantVelocityModel>()) {
  const double g = 9.81;
  Propagator prop(std::move(model), FilterNoiseConfig{}, sc, false, g);
  for (TimeNs t = 0; t <= until; t += 5'000'000) {
    BodyImu s;
    s.t = t;
    s.accel = Eigen::Vector3d(0, 0, g);
    prop.insert(s);
  }
  return prop;
}

// The map height walks per metre travelled, not per second: a body that stands adds nothing, one that moves
// 2 m adds q^2 * 2, at any speed.
TEST(Propagator, TheMapHeightWalksPerMetreTravelled) {
  StateConfig sc;
  sc.map_height = true;
  sc.map_height_random_walk = 0.05;
  const StateLayout L = sc.layout();
  ASSERT_TRUE(L.has(StateBlock::kMapHeight));
  const int o = L.offset(StateBlock::kMapHeight);
  for (const double speed : {0.0, 0.5, 2.0}) {
    Propagator prop = level_still_propagator(sc, 4'000'000'000);
    NavState x;
    x.v_world = {speed * 0.6, speed * 0.8, 0.0};
    StateCov P = StateVec(StateVec::Constant(L.dim(), 1e-4)).asDiagonal();
    Ukf ukf(UkfConfig{}, L);
    ukf.reset(x, P);
    const double seconds = 2.0;
    for (int k = 0; k < 40; ++k) prop.propagate(ukf, k * 50'000'000, (k + 1) * 50'000'000, false);
    EXPECT_NEAR(ukf.covariance()(o, o) - 1e-4, 0.05 * 0.05 * speed * seconds, 1e-9) << speed;
    // Held in place (standstill), it does not walk at all.
    const double before = ukf.covariance()(o, o);
    prop.propagate(ukf, 2'000'000'000, 2'050'000'000, true);
    EXPECT_NEAR(ukf.covariance()(o, o), before, 1e-12);
  }
}

// The map climbs by map_climb per metre moved along the radar's horizontal boresight, signed by the radar's up
// axis: nothing for a sideways move, the opposite sign for a radar mounted upside down.
TEST(Propagator, TheMapClimbsAlongTheBoresight) {
  StateConfig sc;
  sc.map_height = true;
  sc.map_climb = true;
  const StateLayout L = sc.layout();
  ASSERT_TRUE(L.has(StateBlock::kMapClimb));
  const auto climb_after = [&](const Eigen::Vector3d& v_world, const Eigen::Quaterniond& q_body_radar) {
    Propagator prop = level_still_propagator(sc, 2'000'000'000);
    NavState x;
    x.v_world = v_world;
    x.q_body_radar = q_body_radar;
    x.map_climb = 0.02;
    Ukf ukf(UkfConfig{}, L);
    ukf.reset(x, StateVec(StateVec::Constant(L.dim(), 1e-8)).asDiagonal());
    for (int k = 0; k < 20; ++k) prop.propagate(ukf, k * 50'000'000, (k + 1) * 50'000'000, false);
    return ukf.state().map_height_m;  // after 1 s
  };
  const Eigen::Quaterniond ahead = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond upside_down(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond yawed(Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(climb_after({2.0, 0.0, 0.0}, ahead), 0.04, 1e-6);         // 2 m along the boresight
  EXPECT_NEAR(climb_after({0.0, 2.0, 0.0}, ahead), 0.0, 1e-6);          // 2 m sideways
  EXPECT_NEAR(climb_after({2.0, 0.0, 0.0}, upside_down), -0.04, 1e-6);  // the array's up is the world's down
  EXPECT_NEAR(climb_after({2.0, 0.0, 0.0}, yawed), 0.04 * 0.5, 1e-6);   // looking 60 deg off the walk
}

// The attitude of a body riding the plane z = g . (x, y), heading `yaw_rad`: its x axis along the plane in that
// heading, its z axis the plane's normal (-g_x, -g_y, 1).
Eigen::Quaterniond riding_plane(const Eigen::Vector2d& g, double yaw_rad) {
  const Eigen::Vector2d h(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector3d x = Eigen::Vector3d(h.x(), h.y(), g.dot(h)).normalized();
  const Eigen::Vector3d z = Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  return Eigen::Quaterniond(R);
}

// The slope the floor follows is the gradient of the plane the body rides on, whatever its heading, from its
// mount's own up axis; nothing under the threshold, all of it past the blend, half halfway.
TEST(FloorSlope, IsTheGradientOfThePlaneTheBodyRidesOnPastTheThreshold) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const auto slope = [](const Eigen::Quaterniond& q, const Eigen::Vector3d& up_body) {
    return followed_floor_slope(q, up_body, 0.04, 0.02);
  };
  for (const double yaw : {0.0, 1.0, -2.5}) {
    const Eigen::Vector2d g(0.06, -0.03);  // 6.7%
    const Eigen::Vector2d s = slope(riding_plane(g, yaw), up);
    EXPECT_NEAR((s - g).norm(), 0.0, 1e-12) << yaw;
    // Along its heading the followed floor rises as the plane does under it.
    const Eigen::Vector2d h(std::cos(yaw), std::sin(yaw));
    EXPECT_NEAR(s.dot(h), g.dot(h), 1e-12);
    EXPECT_TRUE(slope(riding_plane({0.03, 0.02}, yaw), up).isZero()) << yaw;  // 3.6%: read as attitude error
  }
  EXPECT_NEAR(slope(riding_plane({0.05, 0.0}, 0.3), up).x(), 0.5 * 0.05, 1e-12);  // halfway through the blend
  // A body mounted pitched 5 deg on its level floor: its up axis there is the floor's normal, and it follows
  // the same 8% as a level mount.
  const Eigen::Quaterniond mount(Eigen::AngleAxisd(0.0873, Eigen::Vector3d::UnitY()));
  const Eigen::Vector3d tilted_up = mount.inverse() * up;
  EXPECT_TRUE(slope(mount, tilted_up).isZero());
  EXPECT_NEAR((slope(riding_plane({0.08, 0.0}, 0.0) * mount, tilted_up) - Eigen::Vector2d(0.08, 0.0)).norm(), 0.0,
              1e-12);
  // Upside down (the normal points down): no floor under it to follow.
  EXPECT_TRUE(slope(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())), up).isZero());
}

// The constant-velocity model as one that rides on the floor.
class RidingConstantVelocity : public ConstantVelocityModel {
 public:
  bool rides_on_floor() const override { return true; }
};

// Going up an 8% slope for 1 s, the floor's height rises by 8% of the horizontal step, and only with a model that
// rides on the floor, the floor's normal known and the setting on.
TEST(Propagator, TheFloorFollowsTheSlopeOnlyWhereTheModelRidesOnIt) {
  StateConfig sc;
  sc.floor_height = true;
  const StateLayout L = sc.layout();
  ASSERT_TRUE(L.has(StateBlock::kFloorHeight));
  const auto floor_rise = [&](std::unique_ptr<MotionModel> model, const StateConfig& c, bool normal_known,
                              double grade) {
    Propagator prop = level_still_propagator(c, 1'000'000'000, std::move(model));
    if (normal_known) prop.set_floor_up_body(Eigen::Vector3d::UnitZ());
    NavState x;
    x.q_world_body = riding_plane({grade, 0.0}, 0.0);
    x.v_world = x.q_world_body * Eigen::Vector3d(1.0, 0.0, 0.0);
    Ukf ukf(UkfConfig{}, L);
    ukf.reset(x, StateVec(StateVec::Constant(L.dim(), 1e-10)).asDiagonal());
    for (int k = 0; k < 20; ++k) prop.propagate(ukf, k * 50'000'000, (k + 1) * 50'000'000, false);
    return ukf.state().floor_height_m;
  };
  const double step = 1.0 / std::hypot(1.0, 0.08);  // 1 m along the slope, horizontally
  EXPECT_NEAR(floor_rise(std::make_unique<RidingConstantVelocity>(), sc, true, 0.08), 0.08 * step, 1e-6);
  EXPECT_NEAR(floor_rise(std::make_unique<RidingConstantVelocity>(), sc, true, -0.08), -0.08 * step, 1e-6);
  EXPECT_NEAR(floor_rise(std::make_unique<RidingConstantVelocity>(), sc, true, 0.03), 0.0, 1e-9);
  EXPECT_NEAR(floor_rise(std::make_unique<ConstantVelocityModel>(), sc, true, 0.08), 0.0, 1e-9);
  EXPECT_NEAR(floor_rise(std::make_unique<RidingConstantVelocity>(), sc, false, 0.08), 0.0, 1e-9);
  StateConfig off = sc;
  off.floor_follows_slope = false;
  EXPECT_NEAR(floor_rise(std::make_unique<RidingConstantVelocity>(), off, true, 0.08), 0.0, 1e-9);
}

// A body that rides on the located floor keeps its height above it: the velocity's vertical (here 5 cm/s, the
// pitch's error times the speed) does not move it, the floor's slope does, and the floor's walk moves both
// together. With a model that does not ride, the setting off or the floor not yet located, the velocity moves it.
TEST(Propagator, ABodyRidingTheLocatedFloorMovesWithItsHeight) {
  StateConfig sc;
  sc.floor_height = true;
  sc.floor_height_random_walk = 0.05;
  const StateLayout L = sc.layout();
  const int oz = L.offset(StateBlock::kPosition) + 2;
  const int of = L.offset(StateBlock::kFloorHeight);
  struct After {
    double z, floor, var_z, var_gap;
  };
  const auto after_1s = [&](std::unique_ptr<MotionModel> model, const StateConfig& c, double floor_sigma,
                            double grade) {
    Propagator prop = level_still_propagator(c, 1'000'000'000, std::move(model));
    prop.set_floor_up_body(Eigen::Vector3d::UnitZ());
    NavState x;
    x.q_world_body = riding_plane({grade, 0.0}, 0.0);
    x.v_world = x.q_world_body * Eigen::Vector3d(2.0, 0.0, 0.0) + Eigen::Vector3d(0.0, 0.0, 0.05);
    x.floor_height_m = -0.5;
    StateCov P = StateVec(StateVec::Constant(L.dim(), 1e-10)).asDiagonal();
    P(of, of) = floor_sigma * floor_sigma;
    Ukf ukf(UkfConfig{}, L);
    ukf.reset(x, P);
    for (int k = 0; k < 20; ++k) prop.propagate(ukf, k * 50'000'000, (k + 1) * 50'000'000, false);
    const StateCov& Q = ukf.covariance();
    return After{ukf.state().p_world.z(), ukf.state().floor_height_m, Q(oz, oz),
                 Q(oz, oz) + Q(of, of) - 2.0 * Q(oz, of)};
  };
  const double located = 1e-5, unknown = kFloorUnknownSigma;
  // Level: the riding body stays at its height; the walk (2 m at 0.05 m/sqrt(m)) moves body and floor as one.
  const After ride = after_1s(std::make_unique<RidingConstantVelocity>(), sc, located, 0.0);
  EXPECT_NEAR(ride.z, 0.0, 1e-9);
  EXPECT_NEAR(ride.floor, -0.5, 1e-9);
  EXPECT_NEAR(ride.var_z, 0.05 * 0.05 * 2.0, 1e-6);
  EXPECT_LT(ride.var_gap, 1e-8);
  // Up 8%: body and floor rise 8% of the horizontal step together.
  const double step = 2.0 / std::hypot(1.0, 0.08);
  const After up = after_1s(std::make_unique<RidingConstantVelocity>(), sc, located, 0.08);
  EXPECT_NEAR(up.z, 0.08 * step, 1e-6);
  EXPECT_NEAR(up.floor - up.z, -0.5, 1e-9);
  // Otherwise the velocity's vertical moves the body, and the floor walks on its own.
  StateConfig off = sc;
  off.ride_on_floor = false;
  for (const After& a : {after_1s(std::make_unique<ConstantVelocityModel>(), sc, located, 0.0),
                         after_1s(std::make_unique<RidingConstantVelocity>(), off, located, 0.0),
                         after_1s(std::make_unique<RidingConstantVelocity>(), sc, unknown, 0.0)}) {
    EXPECT_NEAR(a.z, 0.05, 1e-6);
    EXPECT_GT(a.var_gap, 0.05 * 0.05 * 2.0 * 0.99);
  }
}

// A shared random walk moves two coordinates together: their variances and their covariance grow by the same
// amount, so their difference gains nothing; anything else is refused by name.
TEST(Ukf, ASharedVarianceMovesTwoCoordinatesTogether) {
  Ukf ukf;
  const StateCov P0 = StateCov::Identity(12, 12) * 1e-4;
  ukf.reset(NavState{}, P0);
  ukf.add_shared_variance(2, 7, 0.5);
  const StateCov& P = ukf.covariance();
  EXPECT_DOUBLE_EQ(P(2, 2), 1e-4 + 0.5);
  EXPECT_DOUBLE_EQ(P(7, 7), 1e-4 + 0.5);
  EXPECT_DOUBLE_EQ(P(2, 7), 0.5);
  EXPECT_DOUBLE_EQ(P(7, 2), 0.5);
  EXPECT_NEAR(P(2, 2) + P(7, 7) - 2.0 * P(2, 7), 2e-4, 1e-15);
  EXPECT_NEAR((P - P0).cwiseAbs().sum(), 2.0, 1e-12);  // nothing else moved
  EXPECT_THROW(ukf.add_shared_variance(2, 2, 0.1), Error);
  EXPECT_THROW(ukf.add_shared_variance(2, 12, 0.1), Error);
  EXPECT_THROW(ukf.add_shared_variance(2, 7, -1.0), Error);
  EXPECT_THROW(ukf.add_shared_variance(2, 7, std::nan("")), Error);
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
