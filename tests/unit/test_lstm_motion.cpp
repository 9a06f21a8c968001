// The learned motion model's file and forward pass: exact round trip, clear errors on corrupt or mismatched
// files, and the transition it gives the UKF.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "estimator/error.hpp"
#include "estimator/lstm_motion.hpp"
#include "estimator/pipeline.hpp"

namespace mrio {
namespace {

LstmMotionNet random_net(int hidden, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  auto mat = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = static_cast<float>(u(g));  // float-exact, as the file stores
    return m;
  };
  LstmMotionNet n;
  n.hidden = hidden;
  n.window = 20;
  for (auto* d : {&n.forward, &n.backward}) {
    d->w_ih = mat(4 * hidden, 6);
    d->w_hh = mat(4 * hidden, hidden);
    d->b = mat(4 * hidden, 1);
  }
  n.bn_mean = mat(2 * hidden, 1);
  n.bn_var = mat(2 * hidden, 1).cwiseAbs().array() + 0.5;
  n.bn_gamma = mat(2 * hidden, 1).array() + 1.0;
  n.bn_beta = mat(2 * hidden, 1);
  n.head_w = mat(6, 2 * hidden + 3);
  n.head_b = mat(6, 1);
  n.in_mean = mat(6, 1);
  n.in_std = mat(6, 1).cwiseAbs().array() + 0.5;
  n.extra_mean = mat(3, 1);
  n.extra_std = mat(3, 1).cwiseAbs().array() + 0.5;
  n.out_mean = mat(6, 1) * 0.01;
  n.out_std = mat(6, 1).cwiseAbs().array() * 0.01 + 0.001;
  return n;
}

std::vector<Eigen::VectorXd> random_window(unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<Eigen::VectorXd> w(20, Eigen::VectorXd(6));
  for (auto& x : w)
    for (int k = 0; k < 6; ++k) x[k] = nd(g);
  return w;
}

const std::string kDir = std::string(MRIO_BINARY_DIR) + "/";

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(LstmMotion, FileRoundTripsAndPredictsTheSame) {
  // The file stores float32: round the derived values once, then the round trip is exact.
  write_lstm_model(kDir + "net0.mrio", random_net(16, 3));
  const LstmMotionNet n = read_lstm_model(kDir + "net0.mrio");
  write_lstm_model(kDir + "net.mrio", n);
  const LstmMotionNet m = read_lstm_model(kDir + "net.mrio");
  EXPECT_EQ(m.forward.w_hh, n.forward.w_hh);
  EXPECT_EQ(m.head_w, n.head_w);
  const auto w = random_window(5);
  const Eigen::Vector3d v(0.4, 0.01, 0.0);
  EXPECT_EQ(m.predict(w, v), n.predict(w, v));
  // The window matters, and so does the order of its samples (a bidirectional pass is not symmetric).
  auto rev = w;
  std::reverse(rev.begin(), rev.end());
  EXPECT_GT((n.predict(rev, v) - n.predict(w, v)).norm(), 1e-6);
  EXPECT_EQ(m.parameters(), 2u * (4 * 16 * 6 + 4 * 16 * 16 + 4 * 16) + 2u * 32 + 6u * 35 + 6u);
}

TEST(LstmMotion, CorruptTruncatedOrForeignFilesAreRefusedAtLoad) {
  write_lstm_model(kDir + "good.mrio", random_net(8, 1));
  const std::string good = slurp(kDir + "good.mrio");
  auto expect_error = [&](const std::string& bytes, const std::string& words) {
    std::ofstream(kDir + "bad.mrio", std::ios::binary) << bytes;
    try {
      read_lstm_model(kDir + "bad.mrio");
      FAIL() << "accepted: " << words;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(kDir + "bad.mrio: ", 0), 0u) << e.what();
    }
  };
  std::string flipped = good;
  flipped[200] ^= 0x40;
  expect_error(flipped, "checksum mismatch");
  expect_error(good.substr(0, good.size() / 2), "checksum mismatch");
  expect_error("GGUF" + good.substr(4), "no 'MRIOLSTM' magic");
  expect_error("", "no 'MRIOLSTM' magic");
  EXPECT_THROW(read_lstm_model(kDir + "does_not_exist.mrio"), Error);
  // Crafted headers with a valid checksum (found by fuzzing): sizes whose product overflows an int, and a
  // block that claims more values than the file holds. Both are refused before any allocation.
  const auto with_checksum = [](std::string body) {
    std::uint32_t h = 2166136261u;  // FNV-1a, as the format's trailer (docs/motion-model-format.md)
    for (unsigned char c : body) h = (h ^ c) * 16777619u;
    for (int k = 0; k < 4; ++k) body.push_back(static_cast<char>((h >> (8 * k)) & 0xff));
    return body;
  };
  const auto put_u32 = [](std::string& b, std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + static_cast<std::size_t>(k)] = static_cast<char>((v >> (8 * k)) & 0xff);
  };
  std::string body = good.substr(0, good.size() - 4);
  std::string huge = body;
  put_u32(huge, 12, 0x7fffffffu);  // input_dim
  expect_error(with_checksum(huge), "implausible sizes");
  std::string claims = body;
  put_u32(claims, 12 + 4 * 5 + 4 * 3, 0x00ffffffu);  // the first block's value count, after the header
  expect_error(with_checksum(claims), "holds 16777215 values");
  std::string big = body;  // a consistent header and count for a 4096-unit network in a small file
  put_u32(big, 16, 4096);
  put_u32(big, 12 + 4 * 5 + 4 * 3, 4 * 4096 * 6);
  expect_error(with_checksum(big), "remain (truncated)");
}

TEST(LstmMotion, ModelWithOtherInputsIsRefused) {
  LstmMotionNet n = random_net(8, 2);
  n.extra_dim = 2;
  n.extra_mean.resize(2);
  n.extra_std = Eigen::VectorXd::Ones(2);
  n.head_w = Eigen::MatrixXd::Zero(6, 18);
  EXPECT_THROW(LstmMotionModel{n}, Error);
  LstmMotionNet bad = random_net(8, 2);
  bad.head_w.resize(5, 19);
  EXPECT_THROW(bad.validate("x"), Error);
}

TEST(LstmMotion, TransitionMovesEachSigmaPointByItsVelocity) {
  const LstmMotionModel model(random_net(8, 4));
  std::vector<BodyImu> imu;
  for (int k = 0; k < 40; ++k) {
    BodyImu s;
    s.t = 1'000'000'000 + k * 5'000'000;
    s.accel = Eigen::Vector3d(0.1, 0, 9.81);
    imu.push_back(s);
  }
  NavState mean;
  mean.v_world = Eigen::Vector3d(0.5, 0, 0);
  const TimeNs t0 = imu[30].t, t1 = imu[39].t + 5'000'000;
  LstmMotionModel m = model;
  m.begin_step(mean, imu, t0, t1);
  const NavState a = m.propagate(mean, imu, t0, t1);
  NavState faster = mean;
  faster.v_world.x() += 0.2;
  const NavState b = m.propagate(faster, imu, t0, t1);
  // The network's step at the mean, and for the other sigma point that step plus dv * dt
  const double dt = ns_to_seconds(t1 - t0);
  EXPECT_NEAR((b.p_world - a.p_world).x(), 0.2 * dt, 1e-12);
  const Eigen::VectorXd y = LstmInference(model.net()).predict(imu_window(imu, t1, 20), Eigen::Vector3d(0.5, 0, 0));
  EXPECT_LT((a.p_world - y.head<3>() * (dt / model.net().interval_s)).norm(), 1e-12);
}

TEST(LstmMotion, InputSensitivityIsTheNetworksOwnAndPicksTheAxesItPredictsFromTheImu) {
  LstmMotionNet net = random_net(8, 9);
  // The translation's y output ignores the velocity input: that axis is predicted from the IMU alone.
  net.head_w.block(0, 2 * net.hidden, 3, 3).setZero();
  // x and z carry the input velocity (unit sensitivity), as the shipped model does forward.
  for (int i : {0, 2}) net.head_w(i, 2 * net.hidden + i) = net.interval_s * net.extra_std[i] / net.out_std[i];
  LstmMotionModel m(net);
  std::vector<BodyImu> imu;
  for (int k = 0; k < 40; ++k) {
    BodyImu s;
    s.t = 1'000'000'000 + k * 5'000'000;
    s.gyro = Eigen::Vector3d(0.0, 0.0, 0.2);
    s.accel = Eigen::Vector3d(0.1, 0, 9.81);
    imu.push_back(s);
  }
  // Exact against finite differences of the forward pass (the head is linear in the velocity input).
  const auto window = imu_window(imu, imu.back().t, net.window);
  const Eigen::Vector3d v0(0.3, 0.0, 0.0);
  EXPECT_NEAR(m.input_sensitivity()(0, 0), 1.0, 1e-9);
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d dv = 0.01 * Eigen::Vector3d::Unit(j);
    const Eigen::VectorXd d = (net.predict(window, v0 + dv) - net.predict(window, v0)) / net.interval_s / 0.01;
    EXPECT_LT((d.head<3>() - m.input_sensitivity().col(j)).norm(), 1e-9) << j;
  }
  EXPECT_FALSE(m.velocity_observation());  // nothing predicted yet
  NavState mean;
  mean.v_world = v0;
  const TimeNs t0 = imu[30].t, t1 = imu[39].t + 5'000'000;
  m.begin_step(mean, imu, t0, t1);
  const auto o = m.velocity_observation();
  ASSERT_TRUE(o);
  EXPECT_FALSE(o->axes[0]);
  EXPECT_TRUE(o->axes[1]);
  EXPECT_FALSE(o->axes[2]);
  const Eigen::VectorXd y = LstmInference(net).predict(imu_window(imu, t1, net.window), v0);
  EXPECT_NEAR(o->v_body.y(), y[1] / net.interval_s, 1e-12);
}

TEST(LstmMotion, ShippedModelPredictsLateralAndVerticalVelocityFromTheImuAlone) {
  const LstmMotionModel m(read_lstm_model(default_motion_model_file()));
  const Eigen::Matrix3d& J = m.input_sensitivity();
  EXPECT_GT(J(0, 0), 0.5);  // forward: carried from the filter's velocity
  EXPECT_LT(J.row(1).norm(), LstmMotionModel::kIndependentSensitivity);
  EXPECT_LT(J.row(2).norm(), LstmMotionModel::kIndependentSensitivity);
}

TEST(LstmMotion, FloatInferenceAgreesWithTheDoubleReferenceOnTheShippedModel) {
  // GIVEN the shipped model and IMU windows from gentle to saturating (gates at their limits)
  const LstmMotionNet net = read_lstm_model(default_motion_model_file());
  const LstmInference inference(net);
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (const double scale : {0.1, 1.0, 10.0, 1000.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<Eigen::VectorXd> window;
      for (int k = 0; k < net.window; ++k) {
        Eigen::VectorXd x(6);
        for (int i = 0; i < 6; ++i) x[i] = net.in_mean[i] + scale * net.in_std[i] * unit(rng);
        window.push_back(x);
      }
      const Eigen::Vector3d v(0.8 * unit(rng), 0.1 * unit(rng), 0.0);
      // WHEN both evaluate it
      const Eigen::VectorXd ref = net.predict(window, v), got = inference.predict(window, v);
      // THEN they agree to float precision, in units of the output's own spread
      ASSERT_TRUE(got.allFinite()) << "scale " << scale;
      EXPECT_LT(((got - ref).cwiseQuotient(net.out_std)).cwiseAbs().maxCoeff(), 1e-4) << "scale " << scale;
    }
  }
}

// Past 4 sigma of the training velocities the network sees the bound, not the velocity (it extrapolates badly),
// and on the axes it carries from that input the rest of the velocity moves the mean at constant velocity. So
// the mean's step keeps following the velocity state, as every sigma point's does: otherwise the registration,
// which corrects the mean's position, could not correct a velocity beyond the bound (a 1.2 m/s corridor run's
// forward velocity ran to 2.5 m/s and its position 0.7 m past a stop).
TEST(LstmMotion, VelocityFarOutsideTrainingIsClampedThenCarriedAtConstantVelocity) {
  LstmMotionNet net = random_net(8, 6);
  // y is predicted from the IMU alone (no velocity input), x and z carry the velocity input (unit sensitivity,
  // as the shipped model does forward).
  net.head_w.block(0, 2 * net.hidden, 3, 3).setZero();
  for (int i : {0, 2}) net.head_w(i, 2 * net.hidden + i) = net.interval_s * net.extra_std[i] / net.out_std[i];
  LstmMotionModel m(net);
  std::vector<BodyImu> imu(30);
  for (int k = 0; k < 30; ++k) imu[static_cast<std::size_t>(k)].t = 1'000'000'000 + k * 5'000'000;
  const TimeNs t0 = imu[19].t, t1 = imu[29].t;
  NavState a, b;
  const LstmMotionNet& n = m.net();
  a.v_world = n.extra_mean + 4.0 * n.extra_std;    // at the bound
  b.v_world = n.extra_mean + 400.0 * n.extra_std;  // a diverged filter
  m.begin_step(a, imu, t0, t1);
  const NavState pa = m.propagate(a, imu, t0, t1);
  const auto axes = m.velocity_observation()->axes;
  ASSERT_FALSE(axes[0]);
  ASSERT_TRUE(axes[1]);
  ASSERT_FALSE(axes[2]);
  m.begin_step(b, imu, t0, t1);
  const NavState pb = m.propagate(b, imu, t0, t1);   // b's mean
  const NavState pab = m.propagate(a, imu, t0, t1);  // a as a sigma point about b's mean
  const double dt = ns_to_seconds(t1 - t0);
  const Eigen::Vector3d dv = b.v_world - a.v_world;
  // The network ran at the bound both times: b's mean moved by a's step plus dv dt on the carried axes, and
  // on the IMU-only axis by a's step alone.
  EXPECT_NEAR(pb.p_world.x() - pa.p_world.x(), dv.x() * dt, 1e-9);
  EXPECT_NEAR(pb.p_world.z() - pa.p_world.z(), dv.z() * dt, 1e-9);
  EXPECT_NEAR(pb.p_world.y() - pa.p_world.y(), 0.0, 1e-9);
  // A sigma point moves by its velocity's difference from the mean: on the carried axes a lands where it
  // did as the mean, so the mean and its sigma points follow the same law beyond the bound.
  EXPECT_NEAR(pab.p_world.x(), pa.p_world.x(), 1e-9);
  EXPECT_NEAR(pab.p_world.z(), pa.p_world.z(), 1e-9);
  EXPECT_NEAR(pab.p_world.y() - pa.p_world.y(), -dv.y() * dt, 1e-9);
  // Inside the bound nothing is added: the step is the network's own.
  NavState c;
  c.v_world = n.extra_mean + 2.0 * n.extra_std;
  m.begin_step(c, imu, t0, t1);
  const Eigen::VectorXd y = LstmInference(n).predict(imu_window(imu, t1, n.window), c.v_world);
  EXPECT_LT((m.propagate(c, imu, t0, t1).p_world - y.head<3>() * (dt / n.interval_s)).norm(), 1e-9);
}

// The clamp is a setting: a model built with 1 sigma runs the network at 1 sigma for a velocity at 2 sigma and
// carries the rest at constant velocity, where the default 4 sigma runs it at the velocity itself.
TEST(LstmMotion, TheVelocityClampIsASettingInSigmaOfTheTrainingVelocities) {
  LstmMotionNet net = random_net(8, 6);
  // x and z carry the velocity input at half its size (the network's own step then differs from constant velocity)
  net.head_w.block(0, 2 * net.hidden, 3, 3).setZero();
  for (int i : {0, 2}) net.head_w(i, 2 * net.hidden + i) = 0.5 * net.interval_s * net.extra_std[i] / net.out_std[i];
  LstmMotionModel wide(net), tight(net, 1.0);
  std::vector<BodyImu> imu(30);
  for (int k = 0; k < 30; ++k) imu[static_cast<std::size_t>(k)].t = 1'000'000'000 + k * 5'000'000;
  const TimeNs t0 = imu[19].t, t1 = imu[29].t;
  const double dt = ns_to_seconds(t1 - t0);
  const LstmMotionNet& n = wide.net();
  NavState x;
  x.v_world = n.extra_mean + 2.0 * n.extra_std;
  const Eigen::VectorXd at_1 = n.extra_mean + 1.0 * n.extra_std;
  const auto step = [&](const Eigen::VectorXd& v) {
    return Eigen::Vector3d(LstmInference(n).predict(imu_window(imu, t1, n.window), v).head<3>() * (dt / n.interval_s));
  };
  wide.begin_step(x, imu, t0, t1);
  EXPECT_LT((wide.propagate(x, imu, t0, t1).p_world - step(x.v_world)).norm(), 1e-9);
  tight.begin_step(x, imu, t0, t1);
  Eigen::Vector3d expected = step(at_1);
  for (int i : {0, 2}) expected[i] += (x.v_world[i] - at_1[i]) * dt;  // the carried axes
  EXPECT_LT((tight.propagate(x, imu, t0, t1).p_world - expected).norm(), 1e-9);
  EXPECT_GT((expected - step(x.v_world)).norm(), 1e-3);  // and the two differ
}

// Why the Doppler variant clamps at 1 sigma: the shipped model was trained at up to 0.8 m/s (about 2 sigma
// of its forward velocity input), and beyond that its forward step falls short of the velocity it is given.
// Steady forward motion, level and without rotation: at 1.2 m/s the network's own step is 9% short (0.912 of
// v dt), clamped at 1 sigma 2% (0.977: the network at 1 sigma is short by as many centimetres a second).
TEST(LstmMotion, TheShippedModelFallsShortAtSpeedsItWasNotTrainedOnUnlessClamped) {
  const LstmMotionNet net = read_lstm_model(default_motion_model_file());
  ASSERT_LT(net.extra_mean[0] + 2.0 * net.extra_std[0], 1.0);  // 1.2 m/s is outside its training speeds
  std::vector<BodyImu> imu(400);
  for (int k = 0; k < 400; ++k) {
    imu[static_cast<std::size_t>(k)].t = TimeNs{1'000'000'000} + TimeNs{k} * 5'000'000;
    imu[static_cast<std::size_t>(k)].accel = Eigen::Vector3d(0.0, 0.0, 9.81);
  }
  const TimeNs t1 = imu.back().t, t0 = t1 - 50'000'000;
  const double dt = ns_to_seconds(t1 - t0);
  NavState x;
  x.v_world = Eigen::Vector3d(1.2, 0.0, 0.0);
  LstmMotionModel own(net, 4.0), clamped(net, 1.0);
  own.begin_step(x, imu, t0, t1);
  clamped.begin_step(x, imu, t0, t1);
  const double own_ratio = own.propagate(x, imu, t0, t1).p_world.x() / (1.2 * dt);
  const double clamped_ratio = clamped.propagate(x, imu, t0, t1).p_world.x() / (1.2 * dt);
  std::printf("forward step / (v dt) at 1.2 m/s: the network's own %.4f, clamped at 1 sigma %.4f\n", own_ratio,
              clamped_ratio);
  EXPECT_LT(own_ratio, 0.95) << "the network's own forward step at 1.2 m/s";
  EXPECT_LT(std::abs(1.0 - clamped_ratio), 0.5 * std::abs(1.0 - own_ratio)) << "clamped at 1 sigma";
}

}  // namespace
}  // namespace mrio
