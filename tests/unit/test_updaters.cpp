// Each updater alone: a known state and a measurement built from a known truth. The update moves the
// estimate to the truth, the gate refuses an outlier, and over seeded Monte Carlo (truth drawn from the
// filter's own covariance, measurement noise from the updater's own model) the NIS mean lies inside its
// chi-square interval.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "estimator/geometry.hpp"
#include "estimator/health.hpp"
#include "estimator/updaters/baro.hpp"
#include "estimator/updaters/doppler_velocity.hpp"
#include "estimator/updaters/floor.hpp"
#include "estimator/updaters/gravity.hpp"
#include "estimator/updaters/learned_velocity.hpp"
#include "estimator/updaters/registration.hpp"
#include "estimator/updaters/standstill.hpp"

namespace mrio {
namespace {

const StateLayout kFull(true, true, true);  // every block, so that each model's dependence on it is exercised

NavState nominal() {
  NavState x;
  x.p_world = {1.0, -2.0, 0.3};
  x.q_world_body = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0.02, -0.03, 0.8)));
  x.v_world = {0.5, 0.2, 0.0};
  x.b_g = {0.002, -0.001, 0.003};
  x.b_a = {0.02, -0.01, 0.03};
  x.time_offset_s = 0.0;
  x.q_body_radar = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0.0, 0.1, -0.5)));
  x.p_body_radar = {0.1, -0.05, 0.08};
  return x;
}

StateCov prior(const StateLayout& L) {
  // position, attitude, velocity, gyro bias, accel bias, time offset, extrinsic rotation and translation
  return per_block(L, {0.05, 0.01, 0.05, 0.002, 0.02, 0.005, 0.01, 0.01, 0.1}).cwiseAbs2().asDiagonal();
}

// A truth drawn from N(estimate, P) on the manifold.
NavState draw(const NavState& est, const StateCov& P, const StateLayout& L, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  StateVec z(L.dim());
  for (int i = 0; i < L.dim(); ++i) z[i] = n(rng);
  const StateCov C = P.llt().matrixL();
  return boxplus(est, StateVec(C * z), L);
}

Eigen::Vector3d noise3(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return {n(rng), n(rng), n(rng)};
}

ScanContext context(const RadarScan* scan = nullptr) {
  ScanContext c;
  c.scan = scan;
  c.t0 = 0;
  c.t1 = 50'000'000;
  c.imu_mean.n = 10;
  c.imu_mean.duration_s = 0.05;
  return c;
}

// Mean NIS of `trials` updates is inside the 99% interval of a consistent filter.
void expect_consistent(const std::vector<UpdaterResult>& results) {
  double nis = 0.0, dof = 0.0;
  int n = 0;
  for (const auto& r : results) {
    ASSERT_TRUE(std::isfinite(r.nis));
    nis += r.nis;
    dof += r.dof;
    ++n;
  }
  const double lo = chi2_quantile(0.005, dof) / n, hi = chi2_quantile(0.995, dof) / n;
  EXPECT_GT(nis / n, lo) << "mean NIS " << nis / n << " dof " << dof / n;
  EXPECT_LT(nis / n, hi) << "mean NIS " << nis / n << " dof " << dof / n;
}

TEST(Chi2, QuantilesMatchTables) {
  // Standard table values.
  EXPECT_NEAR(chi2_quantile(0.95, 1), 3.841, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.99, 3), 11.345, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.999, 6), 22.458, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.025, 2), 0.0506, 1e-4);
  EXPECT_NEAR(chi2_quantile(0.5, 100), 99.334, 1e-3);
  EXPECT_NEAR(chi2_cdf(chi2_quantile(0.3, 7.5), 7.5), 0.3, 1e-10);
}

// Gravity: specific force R^T g + omega x v_body + b_a.
UpdaterResult gravity_trial(const NavState& truth, const NavState& est, const StateCov& P, std::mt19937& rng,
                            GravityUpdateConfig cfg, Ukf* out = nullptr) {
  Ukf ukf(UkfConfig{}, kFull);
  ukf.reset(est, P);
  ScanContext c = context();
  c.imu_mean.gyro = truth.b_g;  // not turning
  c.imu_mean.accel = truth.q_world_body.conjugate() * Eigen::Vector3d(0, 0, 9.81) + truth.b_a + noise3(rng, cfg.sigma_mps2);
  GravityUpdater g(cfg);
  const UpdaterResult r = g.update(ukf, c);
  if (out) *out = ukf;
  return r;
}

TEST(GravityUpdater, LevelsTheAttitudeAndRefusesAnOutlier) {
  std::mt19937 rng(3);
  NavState truth = nominal(), est = truth;
  est.q_world_body = truth.q_world_body * Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0.03, -0.02, 0.0)));
  StateCov P = prior(kFull);
  P.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * 0.03 * 0.03;
  GravityUpdateConfig cfg;
  cfg.sigma_mps2 = 0.01;
  Ukf ukf(UkfConfig{}, kFull);
  const UpdaterResult r = gravity_trial(truth, est, P, rng, cfg, &ukf);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.dof, 3);
  const Eigen::Vector3d up_t = truth.q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_b = est.q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_a = ukf.state().q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up_a.dot(up_t))), 0.2 * std::acos(std::min(1.0, up_b.dot(up_t))));
  // A 2 g jolt is no gravity reading.
  NavState jolt = truth;
  jolt.b_a += Eigen::Vector3d(19.6, 0.0, 0.0);
  const UpdaterResult o = gravity_trial(jolt, est, P, rng, cfg);
  EXPECT_FALSE(o.accepted);
  EXPECT_EQ(o.reason, "gated");
}

TEST(GravityUpdater, GravityIsSeenAtTheIntervalsMiddle) {
  // GIVEN a still body rolling at 0.7 rad/s (a hand's sway) over a 0.1 s interval (10 Hz, the real bag's rate),
  // the filter exactly at the truth at t1, and the interval's mean specific force from ten samples of
  // R(t)^T g, R(t) = R(t1) exp(omega (t - t1))
  NavState truth = nominal();
  truth.v_world.setZero();
  const Eigen::Vector3d w(0.7, 0.0, 0.0);
  const double dt = 0.1;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int k = 0; k < 10; ++k) {
    const double tau = -dt + (k + 0.5) * dt / 10;  // t - t1
    const Eigen::Quaterniond q = truth.q_world_body * Eigen::Quaterniond(so3_exp(w * tau));
    f += q.conjugate() * Eigen::Vector3d(0, 0, 9.81) / 10;
  }
  f += truth.b_a;
  Ukf ukf(UkfConfig{}, kFull);
  StateCov P = prior(kFull);
  P.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * 0.03 * 0.03;
  ukf.reset(truth, P);
  ScanContext c = context();
  c.imu_mean.gyro = w + truth.b_g;
  c.imu_mean.accel = f;
  c.imu_mean.duration_s = dt;
  GravityUpdateConfig cfg;
  cfg.sigma_mps2 = 0.01;
  // WHEN the gravity update takes it
  ASSERT_TRUE(GravityUpdater(cfg).update(ukf, c).accepted);
  // THEN the attitude stays at the truth: read at t1, the mean would tilt it by omega dt / 2 (2 deg)
  const Eigen::Vector3d up_t = truth.q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_a = ukf.state().q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up_a.dot(up_t))), 0.02 * 0.5 * w.norm() * dt);
}

TEST(GravityUpdater, AnAccelerationTheFilterMeasuredIsNotReadAsTilt) {
  // GIVEN a level platform, level in the filter too, pushed forward at 1 m/s^2 (straight, no turn): its mean
  // specific force is g plus the acceleration, which read as gravity means 5.8 deg of pitch
  NavState truth;
  truth.q_world_body = Eigen::Quaterniond::Identity();
  const StateLayout L;
  StateCov P = prior(L);
  P.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * deg_to_rad(3.0) * deg_to_rad(3.0);
  const Eigen::Vector3d accel_body(1.0, 0.0, 0.0);
  ScanContext c = context();
  c.imu_mean.gyro = Eigen::Vector3d::Zero();
  c.imu_mean.accel = Eigen::Vector3d(0, 0, 9.81) + accel_body;
  c.velocity_rate_body = accel_body;  // what the filter's own velocities say
  const auto pitch_after = [&](const GravityUpdateConfig& cfg) {
    Ukf ukf(UkfConfig{}, L);
    ukf.reset(truth, P);
    GravityUpdater(cfg).update(ukf, c);
    const Eigen::Vector3d up = ukf.state().q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
    return std::acos(std::min(1.0, up.z()));
  };
  GravityUpdateConfig unmodelled;  // the acceleration left as noise
  unmodelled.acceleration_window_s = 0.0;
  GravityUpdateConfig compensated = unmodelled;
  compensated.acceleration_window_s = 0.5;
  compensated.compensate_acceleration = true;
  compensated.acceleration_share = 0.5;
  GravityUpdateConfig widened = compensated;
  widened.compensate_acceleration = false;
  widened.acceleration_share = 1.0;
  // THEN left unmodelled it tilts the filter by degrees; subtracted it leaves the attitude level; only widening
  // the noise by it tilts less than leaving it unmodelled
  const double tilt_unmodelled = pitch_after(unmodelled), tilt_compensated = pitch_after(compensated),
               tilt_widened = pitch_after(widened);
  EXPECT_GT(tilt_unmodelled, deg_to_rad(2.0));
  EXPECT_LT(tilt_compensated, deg_to_rad(0.05));
  EXPECT_LT(tilt_widened, 0.7 * tilt_unmodelled);
  // AND with compensate_riding (on) only widening where the model does not ride on its floor (a hand's sway is
  // faster than the window), it is subtracted where it does
  GravityUpdateConfig riding = widened;
  ASSERT_TRUE(riding.compensate_riding);
  EXPECT_DOUBLE_EQ(pitch_after(riding), tilt_widened);
  c.rides_on_floor = true;
  EXPECT_LT(pitch_after(riding), deg_to_rad(0.05));
  riding.compensate_riding = false;
  EXPECT_DOUBLE_EQ(pitch_after(riding), tilt_widened);
  c.rides_on_floor = false;
  // AND without the filter's acceleration (the run's first window) the update is the unmodelled one
  c.velocity_rate_body.reset();
  EXPECT_DOUBLE_EQ(pitch_after(compensated), tilt_unmodelled);
}

TEST(GravityUpdater, NisIsChiSquareOverMonteCarlo) {
  std::mt19937 rng(11);
  const NavState est = nominal();
  const StateCov P = prior(kFull);
  std::vector<UpdaterResult> rs;
  for (int i = 0; i < 400; ++i) rs.push_back(gravity_trial(draw(est, P, kFull, rng), est, P, rng, {}));
  expect_consistent(rs);
}

// The barometric formula against the ICAO standard atmosphere's own (troposphere, lapse rate L = 6.5 K/km):
// p = p0 (1 - L h / T0)^(g0 M / (R L)). Our isothermal form agrees to second order in h, within 2 mm over the
// 10 m a building floor spans, and 1 hPa is the textbook 8.3-8.4 m near sea level.
TEST(Barometer, HeightFormulaMatchesTheStandardAtmosphere) {
  const double p0 = 101325.0, T0 = 288.15, L = 0.0065, g0 = 9.80665, M = 0.0289644, R = 8.3144598;
  for (double h : {-3.0, 0.5, 2.0, 10.0}) {
    const double p_isa = p0 * std::pow(1.0 - L * h / T0, g0 * M / (R * L));
    EXPECT_NEAR(barometric_height_m(p_isa, p0), h, 0.002) << h;
    EXPECT_NEAR(barometric_height_m(pressure_at_height_pa(h, p0), p0), h, 1e-9) << h;
  }
  EXPECT_NEAR(barometric_height_m(p0 - 100.0, p0), 8.35, 0.05);
  EXPECT_GT(pressure_at_height_pa(-1.0, p0), p0);  // lower is denser
}

TEST(Barometer, BufferFormsItsReferenceAndAveragesAnInterval) {
  BaroBuffer b(4);
  const double p0 = 100000.0;
  for (int i = 1; i <= 4; ++i) {
    EXPECT_FALSE(b.reference_pa()) << i;
    EXPECT_TRUE(b.insert(BaroSample{i * 20'000'000LL, p0 + (i % 2 ? 1.0 : -1.0)}));
  }
  ASSERT_TRUE(b.reference_pa());
  EXPECT_DOUBLE_EQ(*b.reference_pa(), p0);
  EXPECT_EQ(b.reference_t(), 50'000'000);
  // Refused: a pressure that is not finite and positive, a time that does not increase.
  EXPECT_FALSE(b.insert(BaroSample{100'000'000, std::nan("")}));
  EXPECT_FALSE(b.insert(BaroSample{100'000'000, -5.0}));
  EXPECT_FALSE(b.insert(BaroSample{80'000'000, p0}));
  // Two samples 1 m up in (80, 120] ms; the reference's height is 0.25 m on the filter's scale.
  EXPECT_TRUE(b.insert(BaroSample{100'000'000, pressure_at_height_pa(1.0, p0)}));
  EXPECT_TRUE(b.insert(BaroSample{120'000'000, pressure_at_height_pa(1.0, p0)}));
  EXPECT_TRUE(b.insert(BaroSample{140'000'000, pressure_at_height_pa(9.0, p0)}));
  const std::optional<BaroMean> m = b.mean(80'000'000, 120'000'000, 0.25);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->n, 2);
  EXPECT_NEAR(m->height_m, 1.25, 1e-9);
  EXPECT_EQ(m->t, 110'000'000);
  EXPECT_FALSE(b.mean(140'000'000, 160'000'000, 0.0));  // no sample in the interval
  b.trim_before(130'000'000);
  EXPECT_FALSE(b.mean(0, 120'000'000, 0.0));
  EXPECT_TRUE(b.mean(0, 140'000'000, 0.0));
}

// The height a barometer sees is the state's height plus its bias, carried back to the samples' mean time.
UpdaterResult baro_trial(const NavState& truth, const NavState& est, const StateCov& P, std::mt19937& rng,
                         const BaroConfig& cfg, int n, Ukf* out = nullptr) {
  const StateLayout L(true, true, true, true);
  ScanContext c = context();
  BaroMean m;
  m.n = n;
  m.t = c.t1 - 20'000'000;
  std::normal_distribution<double> noise(0.0, cfg.sigma_m / std::sqrt(n));
  m.height_m = truth.p_world.z() - 0.02 * truth.v_world.z() + truth.baro_bias_m + noise(rng);
  c.baro = m;
  Ukf local(UkfConfig{}, L);
  Ukf& ukf = out ? *out : local;
  ukf.reset(est, P);
  return BaroUpdater(cfg).update(ukf, c);
}

TEST(BaroUpdater, PullsTheHeightRefusesAnOutlierAndIsConsistent) {
  const StateLayout L(true, true, true, true);
  std::mt19937 rng(17);
  NavState truth = nominal();
  truth.v_world.z() = 0.4;
  truth.baro_bias_m = 0.1;
  NavState est = truth;
  est.p_world.z() += 0.5;
  StateCov P = prior(L);
  P(2, 2) = 0.5 * 0.5;
  BaroConfig cfg;
  cfg.sigma_m = 0.3;
  Ukf ukf(UkfConfig{}, L);
  const UpdaterResult r = baro_trial(truth, est, P, rng, cfg, 25, &ukf);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.dof, 1);
  EXPECT_LT(std::abs(ukf.state().p_world.z() - truth.p_world.z()), 0.15);
  // The bias (prior 0.1 m) takes little of a 0.5 m height error: the height's prior is the loose one.
  EXPECT_LT(std::abs(ukf.state().baro_bias_m - est.baro_bias_m), 0.05);
  // 20 m off is no barometer reading.
  NavState far = truth;
  far.baro_bias_m += 20.0;
  const UpdaterResult o = baro_trial(far, est, P, rng, cfg, 25);
  EXPECT_FALSE(o.accepted);
  EXPECT_EQ(o.reason, "gated");
  // Nothing to do without samples, or without the bias in the state.
  Ukf plain(UkfConfig{}, kFull);
  plain.reset(est, prior(kFull));
  ScanContext c = context();
  EXPECT_FALSE(BaroUpdater(cfg).update(plain, c).attempted);
  c.baro = BaroMean{0.0, c.t1, 1};
  EXPECT_FALSE(BaroUpdater(cfg).update(plain, c).attempted);

  std::vector<UpdaterResult> rs;
  const NavState mean = nominal();
  for (int i = 0; i < 400; ++i) rs.push_back(baro_trial(draw(mean, prior(L), L, rng), mean, prior(L), rng, {}, 5));
  expect_consistent(rs);
}

// The floor: returns from a floor at world height `floor_z` (ranges 1.5-6 m around the radar) and from walls
// (heights spread from the floor to a metre above the radar), seen from the state `truth`. Each floor return's
// height carries the updater's own per-point noise, and the whole scan `scene_offset_m` more (what the floor band's
// mean is off by).
RadarScan floor_scan(const NavState& truth, double floor_z, int floor_points, int wall_points, std::mt19937& rng,
                     const FloorConfig& cfg = {}, double scene_offset_m = 0.0) {
  const Eigen::Isometry3d T_wr = truth.T_world_body() * truth.T_body_radar();
  const Eigen::Vector3d o = T_wr.translation();
  std::uniform_real_distribution<double> az(-1.0, 1.0), range(1.5, 6.0), u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d fwd = T_wr.linear().col(0);
  const double yaw = std::atan2(fwd.y(), fwd.x());
  RadarScan scan;
  scan.t = 50'000'000;
  const auto add = [&](const Eigen::Vector3d& world) {
    RadarDetection d;
    d.p_radar = T_wr.inverse() * world;
    d.snr_db = 15.0;
    scan.detections.push_back(d);
  };
  for (int i = 0; i < floor_points; ++i) {
    const double a = yaw + az(rng), r = range(rng);
    Eigen::Vector3d p(o.x() + r * std::cos(a), o.y() + r * std::sin(a), floor_z);
    const double slant = (p - o).norm();
    p.z() += scene_offset_m + std::hypot(cfg.point_sigma_m, cfg.elevation_sigma_rad * slant) * n(rng);
    add(p);
  }
  for (int i = 0; i < wall_points; ++i) {
    const double a = yaw + az(rng);
    add({o.x() + 5.0 * std::cos(a), o.y() + 5.0 * std::sin(a), floor_z + u(rng) * (o.z() - floor_z + 1.0)});
  }
  return scan;
}

const StateLayout kFloor(false, false, false, false, false, false, true);

// The prior with the floor unknown (before it is located) or known to `floor_sigma`.
StateCov floor_prior(double floor_sigma) {
  StateCov P = prior(kFloor);
  const int of = kFloor.offset(StateBlock::kFloorHeight);
  P(of, of) = floor_sigma * floor_sigma;
  return P;
}

TEST(FloorUpdater, TheDensestBandIsTheFloorsLayer) {
  std::mt19937 rng(3);
  std::normal_distribution<double> layer(-0.6, 0.1);
  std::uniform_real_distribution<double> wall(-0.6, 1.4);
  std::vector<double> h;
  for (int i = 0; i < 200; ++i) h.push_back(layer(rng));
  for (int i = 0; i < 200; ++i) h.push_back(wall(rng));
  EXPECT_NEAR(densest_band(h, 0.3), -0.6, 0.06);
  EXPECT_TRUE(std::isnan(densest_band({}, 0.3)));
  EXPECT_DOUBLE_EQ(densest_band({0.25}, 0.3), 0.25);
}

TEST(FloorUpdater, LocatesTheFloorThenHoldsTheHeightOnlyAndRefusesAnOutlier) {
  std::mt19937 rng(11);
  const NavState truth = nominal();  // body at 0.3 m, radar about 0.38 m
  const double floor_z = -0.6;
  FloorConfig cfg;
  Ukf ukf(UkfConfig{}, kFloor);
  ukf.reset(truth, floor_prior(kFloorUnknownSigma));
  EXPECT_FALSE(FloorUpdater::located(ukf));
  FloorUpdater floor(cfg);
  // GIVEN scans of 10 floor and 10 wall returns: nothing is measured while the floor is located (40 returns
  // below the radar), then the block sits at the floor (the wall feet in its band lift it by centimetres),
  // correlated with the body's height.
  int scans = 0;
  while (!FloorUpdater::located(ukf) && scans < 10) {
    const RadarScan scan = floor_scan(truth, floor_z, 10, 10, rng, cfg);
    EXPECT_FALSE(floor.update(ukf, context(&scan)).attempted);
    ++scans;
  }
  ASSERT_TRUE(FloorUpdater::located(ukf));
  EXPECT_LE(scans, 4);
  EXPECT_GT(ukf.state().floor_height_m, floor_z - 0.02);
  EXPECT_LT(ukf.state().floor_height_m, floor_z + 0.1);
  const int of = kFloor.offset(StateBlock::kFloorHeight);
  EXPECT_NEAR(ukf.covariance()(of, 2), ukf.covariance()(2, 2), 1e-12);
  // WHEN the body's height is 0.2 m off (its sigma 0.2 m), the floor known
  NavState est = ukf.state();
  est.floor_height_m = floor_z;
  est.p_world.z() += 0.2;
  StateCov P = ukf.covariance();
  P(2, 2) = 0.04;
  P(of, 2) = P(2, of) = 0.0;
  P(of, of) = 0.02 * 0.02;
  ukf.reset(est, P);
  // THEN a few scans' floor returns bring it back, and leave the attitude alone (the floor measures height only)
  for (int i = 0; i < 5; ++i) {
    const RadarScan scan = floor_scan(truth, floor_z, 10, 0, rng, cfg);
    const UpdaterResult r = floor.update(ukf, context(&scan));
    EXPECT_TRUE(r.accepted) << i;
    EXPECT_EQ(r.dof, 1);
  }
  EXPECT_NEAR(ukf.state().p_world.z(), truth.p_world.z(), 0.05);
  EXPECT_LT(Eigen::AngleAxisd(ukf.state().q_world_body.conjugate() * truth.q_world_body).angle(), 1e-9);
  // AND a floor 0.28 m higher than the filter knows it (inside the band) is refused by the gate
  FloorConfig exact;
  exact.point_sigma_m = 1e-6;
  exact.elevation_sigma_rad = 0.0;
  const RadarScan raised = floor_scan(ukf.state(), floor_z + 0.28, 20, 0, rng, exact);
  const UpdaterResult o = floor.update(ukf, context(&raised));
  EXPECT_TRUE(o.attempted);
  EXPECT_FALSE(o.accepted);
  EXPECT_EQ(o.reason, "gated");
  // AND two floor returns are too few; a state without the block or a context without a scan has nothing to do
  const RadarScan sparse = floor_scan(truth, floor_z, 2, 0, rng, cfg);
  EXPECT_EQ(floor.update(ukf, context(&sparse)).reason, "too few floor points");
  Ukf plain(UkfConfig{}, kFull);
  plain.reset(truth, prior(kFull));
  EXPECT_FALSE(FloorUpdater(cfg).update(plain, context(&sparse)).attempted);
  EXPECT_FALSE(floor.update(ukf, context()).attempted);
}

TEST(FloorUpdater, AFloorThatIsNoLayerIsNotLocatedWhenAPeakIsAskedFor) {
  // Returns spread evenly from the floor to above the radar: no layer. With min_peak_ratio the updater keeps
  // gathering; without it (the default) it takes the densest band all the same.
  std::mt19937 rng(4);
  const NavState truth = nominal();
  FloorConfig strict;
  strict.min_peak_ratio = 1.5;
  Ukf a(UkfConfig{}, kFloor), b(UkfConfig{}, kFloor);
  a.reset(truth, floor_prior(kFloorUnknownSigma));
  b.reset(truth, floor_prior(kFloorUnknownSigma));
  FloorUpdater fa(strict), fb(FloorConfig{});
  for (int i = 0; i < 10; ++i) {
    const RadarScan scan = floor_scan(truth, -0.6, 0, 20, rng);
    fa.update(a, context(&scan));
    fb.update(b, context(&scan));
  }
  EXPECT_FALSE(FloorUpdater::located(a));
  EXPECT_TRUE(FloorUpdater::located(b));
  // A real floor passes the same test.
  for (int i = 0; i < 10 && !FloorUpdater::located(a); ++i) {
    const RadarScan scan = floor_scan(truth, -0.6, 10, 10, rng);
    fa.update(a, context(&scan));
  }
  EXPECT_TRUE(FloorUpdater::located(a));
}

TEST(FloorUpdater, NisIsChiSquareOverMonteCarlo) {
  // Truth drawn from the filter's covariance (attitude tight: the measurement leaves its uncertainty out, see
  // floor.cpp), floor returns with the updater's own noise and a scene offset of scene_sigma_m per scan.
  std::mt19937 rng(23);
  FloorConfig cfg;
  cfg.elevation_sigma_rad = 0.02;  // the returns' noise well inside the band, which would truncate it
  NavState mean = nominal();
  mean.floor_height_m = -0.6;
  StateCov P = floor_prior(0.03);
  P.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * 1e-8;
  std::normal_distribution<double> scene(0.0, cfg.scene_sigma_m);
  std::vector<UpdaterResult> rs;
  for (int i = 0; i < 400; ++i) {
    const NavState truth = draw(mean, P, kFloor, rng);
    const RadarScan scan = floor_scan(truth, truth.floor_height_m, 8, 0, rng, cfg, scene(rng));
    Ukf ukf(UkfConfig{}, kFloor);
    ukf.reset(mean, P);
    const UpdaterResult r = FloorUpdater(cfg).update(ukf, context(&scan));
    ASSERT_TRUE(r.attempted) << i;
    rs.push_back(r);
  }
  expect_consistent(rs);
}

// A motion model that only reports a velocity observation.
class FixedObservation : public MotionModel {
 public:
  std::string name() const override { return "fixed"; }
  NavState propagate(const NavState& x, const std::vector<BodyImu>&, TimeNs, TimeNs) const override { return x; }
  std::optional<BodyVelocityObservation> velocity_observation() const override { return obs; }
  BodyVelocityObservation obs;
};

TEST(LearnedVelocityUpdater, PullsTheObservedAxesOnlyAndIsConsistent) {
  std::mt19937 rng(5);
  const NavState est = nominal();
  const StateCov P = prior(kFull);
  LearnedVelocityConfig cfg;
  FixedObservation model;
  model.obs.axes = {false, true, true};
  LearnedVelocityUpdater u(cfg, model);
  std::vector<UpdaterResult> rs;
  for (int i = 0; i < 400; ++i) {
    const NavState truth = draw(est, P, kFull, rng);
    model.obs.v_body = truth.q_world_body.conjugate() * truth.v_world + noise3(rng, cfg.sigma_mps);
    Ukf ukf(UkfConfig{}, kFull);
    ukf.reset(est, P);
    rs.push_back(u.update(ukf, context()));
    EXPECT_EQ(rs.back().dof, 2);
    if (i == 0) {
      // The observed body axes move to the truth; the forward one barely does.
      const Eigen::Vector3d vb_t = truth.q_world_body.conjugate() * truth.v_world;
      const Eigen::Vector3d vb_0 = est.q_world_body.conjugate() * est.v_world;
      const Eigen::Vector3d vb_1 = ukf.state().q_world_body.conjugate() * ukf.state().v_world;
      EXPECT_LT(std::abs(vb_1.y() - vb_t.y()), std::abs(vb_0.y() - vb_t.y()) * 0.6 + 0.02);
      EXPECT_LT(std::abs(vb_1.x() - vb_0.x()), 0.01);
    }
  }
  expect_consistent(rs);
}

TEST(StandstillUpdater, StopsTheVelocityAndIsConsistent) {
  std::mt19937 rng(7);
  StandstillConfig cfg;
  StandstillUpdater u(cfg, 1e-4);
  StateCov P = prior(kFull);
  std::vector<UpdaterResult> rs;
  for (int i = 0; i < 400; ++i) {
    // The truth stands (up to the updater's velocity and yaw-rate sigmas); the estimate is off by P.
    NavState truth = nominal();
    truth.v_world = noise3(rng, cfg.velocity_sigma_mps);
    const NavState est = draw(truth, P, kFull, rng);
    ScanContext c = context();
    c.standstill = true;
    c.imu_mean.duration_s = 10.0;  // the gyro's white noise averages out; the yaw-rate sigma dominates
    std::normal_distribution<double> yaw(0.0, cfg.yaw_rate_sigma_radps);
    c.imu_mean.gyro = truth.q_world_body.conjugate() * Eigen::Vector3d(0, 0, yaw(rng)) + truth.b_g;
    Ukf ukf(UkfConfig{}, kFull);
    ukf.reset(est, P);
    const UpdaterResult r = u.update(ukf, c);
    ASSERT_TRUE(r.attempted);
    if (!r.accepted) continue;  // the 99% gate refuses about 1 in 100; their NIS has no yaw-rate part
    rs.push_back(r);
    EXPECT_EQ(r.dof, 4);
    EXPECT_LT(ukf.state().v_world.norm(), est.v_world.norm() + 1e-12);
  }
  EXPECT_GT(rs.size(), 380u);
  expect_consistent(rs);
  // Not a standstill scan: nothing attempted.
  Ukf ukf(UkfConfig{}, kFull);
  ukf.reset(nominal(), P);
  EXPECT_FALSE(u.update(ukf, context()).attempted);
  // Walking at 0.5 m/s with a tight prior is refused.
  NavState moving = nominal();
  moving.v_world = {0.5, 0.0, 0.0};
  StateCov tight = P;
  tight.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() * 1e-4;
  ukf.reset(moving, tight);
  ScanContext c = context();
  c.standstill = true;
  EXPECT_EQ(u.update(ukf, c).reason, "gated");
}

// A hand's sway at rest: roll and pitch 2 deg at 1.8 Hz, a quarter period apart, the heading fixed. The body
// turns about world-vertical at -d roll/dt sin pitch (ZYX angles), on average -A^2 w / 2 = -0.0069 rad/s, with no
// heading change. The gyro reads the body rate plus a bias; the samples are exact for the zero-order hold the
// propagator integrates with.
Eigen::Quaterniond sway_attitude(double t) {
  const double a = 2.0 * M_PI / 180.0, w = 2.0 * M_PI * 1.8;
  return Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(a * std::cos(w * t), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(a * std::sin(w * t), Eigen::Vector3d::UnitX()));
}

TEST(StandstillUpdater, AHandsSwayAtRestIsNoYawRate) {
  const Eigen::Vector3d bias(0.002, -0.003, 0.0015);
  const TimeNs dt = 5'000'000;
  std::vector<BodyImu> imu;
  for (TimeNs t = 0; t <= 3'000'000'000; t += dt) {
    BodyImu s;
    s.t = t;
    s.gyro = so3_log((sway_attitude(ns_to_seconds(t)).conjugate() * sway_attitude(ns_to_seconds(t + dt)))
                         .toRotationMatrix()) /
                 ns_to_seconds(dt) +
             bias;
    s.accel = sway_attitude(ns_to_seconds(t)).conjugate() * Eigen::Vector3d(0, 0, 9.81);
    imu.push_back(s);
  }
  // The heading rate of the true attitude through the true rates is zero; the world-vertical rate is not.
  double world_z = 0.0;
  for (const BodyImu& s : imu) world_z += (sway_attitude(ns_to_seconds(s.t)) * (s.gyro - bias)).z();
  world_z /= static_cast<double>(imu.size());
  EXPECT_NEAR(world_z, -0.0069, 0.0005);
  EXPECT_NEAR(heading_rate(sway_attitude(0.4), bias, imu, 400'000'000, 450'000'000), 0.0, 1e-9);
  // GIVEN 2 s of standstill scans, the filter's gyro bias starting at 0 (sigma 5 mrad/s)
  const auto run = [&](bool with_samples) {
    StandstillConfig cfg;
    StandstillUpdater u(cfg, 1e-4);
    NavState x;
    StateCov P = prior(StateLayout());
    P.block<3, 3>(9, 9) = Eigen::Matrix3d::Identity() * 0.005 * 0.005;
    Ukf ukf(UkfConfig{}, StateLayout());
    ukf.reset(x, P);
    for (int k = 1; k <= 40; ++k) {
      ScanContext c = context();
      c.t0 = (k - 1) * 50'000'000LL;
      c.t1 = k * 50'000'000LL;
      c.standstill = true;
      c.imu_mean.n = 0;
      c.imu_mean.gyro.setZero();
      for (const BodyImu& s : imu)
        if (s.t >= c.t0 && s.t < c.t1) c.imu_mean.gyro += s.gyro, ++c.imu_mean.n;
      c.imu_mean.gyro /= c.imu_mean.n;
      c.imu_mean.duration_s = 0.05;
      c.imu = with_samples ? &imu : nullptr;
      NavState at = ukf.state();
      at.q_world_body = sway_attitude(ns_to_seconds(c.t1));  // the attitude known, as the gravity update keeps it
      ukf.reset(at, ukf.covariance());
      EXPECT_TRUE(u.update(ukf, c).accepted) << k;
    }
    return ukf.state().b_g.z();
  };
  // THEN the heading rate over each interval finds the bias; the mean rate about world-vertical, the old model,
  // took the sway's -0.0069 rad/s for bias
  EXPECT_NEAR(run(true), bias.z(), 3e-4);
  EXPECT_LT(run(false), bias.z() - 3e-3);
}

// Static points all around the radar whose radial velocities follow its velocity (radar frame).
RadarScan doppler_scan(const Eigen::Vector3d& v_radar, double sigma, std::mt19937& rng) {
  RadarScan s;
  s.frame = 9;
  std::uniform_real_distribution<double> az(-1.0, 1.0), el(-0.4, 0.4);
  std::normal_distribution<double> n(0.0, sigma);
  for (int i = 0; i < 60; ++i) {
    const double a = az(rng), e = el(rng);
    const Eigen::Vector3d u(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    RadarDetection d;
    d.p_radar = 4.0 * u;
    d.doppler_mps = -u.dot(v_radar) + n(rng);
    d.snr_db = 20.0;
    s.detections.push_back(d);
  }
  return s;
}

Eigen::Vector3d radar_velocity(const NavState& x, const Eigen::Vector3d& gyro) {
  const Eigen::Vector3d w = gyro - x.b_g;
  return x.q_body_radar.conjugate() * (x.q_world_body.conjugate() * x.v_world + w.cross(x.p_body_radar));
}

TEST(DopplerVelocityUpdater, MeasuresTheRadarVelocityThroughTheExtrinsicAndIsConsistent) {
  std::mt19937 rng(13);
  DopplerUpdateConfig cfg;
  cfg.enabled = true;
  cfg.covariance_scale = 1.0;  // the scan's noise is white and its geometry known: the LS covariance is honest
  cfg.vertical_scale = 1.0;
  cfg.ego.sigma_floor_mps = 0.01;
  cfg.ego.inlier_threshold_mps = 0.1;
  DopplerVelocityUpdater u(cfg);
  const NavState est = nominal();
  StateCov P = prior(kFull);
  std::vector<UpdaterResult> rs;
  const Eigen::Vector3d gyro(0.05, -0.02, 0.4);
  for (int i = 0; i < 300; ++i) {
    const NavState truth = draw(est, P, kFull, rng);
    // The time offset block: the scan was taken at truth's offset, the propagation used est's (0).
    ScanContext c = context();
    c.imu_now.gyro = gyro;
    c.imu_now.accel = truth.q_world_body.conjugate() * Eigen::Vector3d(0, 0, 9.81) + truth.b_a;  // no acceleration
    const NavState at_scan = at_scan_time(truth, c);
    const RadarScan scan = doppler_scan(radar_velocity(at_scan, gyro), 0.03, rng);
    c.scan = &scan;
    Ukf ukf(UkfConfig{}, kFull);
    ukf.reset(est, P);
    rs.push_back(u.update(ukf, c));
    ASSERT_TRUE(rs.back().attempted);
    EXPECT_EQ(rs.back().dof, 3);
  }
  expect_consistent(rs);
  // A scan of a radar moving 1 m/s sideways against a filter sure of 0.5 m/s forward is refused.
  StateCov tight = P * 1e-4;
  Ukf ukf(UkfConfig{}, kFull);
  ukf.reset(est, tight);
  const RadarScan wrong = doppler_scan(Eigen::Vector3d(0.0, 1.0, 0.0), 0.03, rng);
  ScanContext c = context(&wrong);
  c.imu_now.gyro = gyro;
  EXPECT_EQ(u.update(ukf, c).reason, "gated");
  // Too few points: no estimate.
  RadarScan few = wrong;
  few.detections.resize(3);
  c.scan = &few;
  EXPECT_EQ(u.update(ukf, c).reason, "no estimate");
}

// A forward-looking radar's cone of points, their Doppler rounded to whole bins as the chip reports it: in a
// steady motion they read only a few bins, so their rounding is one error shared by all.
RadarScan quantised_cone_scan(const Eigen::Vector3d& v_radar, double bin, std::mt19937& rng, double az_half = 0.4,
                              double el_half = 0.1, int points = 60) {
  RadarScan s;
  s.frame = 9;
  std::uniform_real_distribution<double> az(-az_half, az_half), el(-el_half, el_half);
  for (int i = 0; i < points; ++i) {
    const double a = az(rng), e = el(rng);
    const Eigen::Vector3d u(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    RadarDetection d;
    d.p_radar = 4.0 * u;
    d.doppler_mps = bin * std::round(-u.dot(v_radar) / bin);
    d.snr_db = 20.0;
    s.detections.push_back(d);
  }
  return s;
}

TEST(DopplerVelocityUpdater, TheRoundingThePointsShareIsInItsNoise) {
  // GIVEN the shipped .cfg's 0.285 m/s bins and a radar whose points all lie within 23 deg of boresight
  const double bin = 0.2853;
  auto mean_nis = [&](bool shared) {
    std::mt19937 rng(29);
    DopplerUpdateConfig cfg;
    cfg.enabled = true;
    cfg.shared_quantisation = shared;
    cfg.covariance_scale = 1.0;  // no inflation for angle errors: the points' directions are exact here
    cfg.vertical_scale = 1.0;
    cfg.ego.bin_mps = bin;
    cfg.ego.sigma_floor_mps = bin / std::sqrt(12.0);
    DopplerVelocityUpdater u(cfg);
    const NavState est = nominal();
    const StateCov P = prior(kFull) * 1e-3;  // a filter that knows its velocity to a few cm/s, as in a steady run
    const Eigen::Vector3d gyro(0.0, 0.0, 0.1);
    double nis = 0.0;
    int n = 0, few_bins = 0;
    for (int i = 0; i < 200; ++i) {
      const NavState truth = draw(est, P, kFull, rng);
      ScanContext c = context();
      c.imu_now.gyro = gyro;
      const RadarScan scan = quantised_cone_scan(radar_velocity(at_scan_time(truth, c), gyro), bin, rng);
      c.scan = &scan;
      const EgoVelocityResult ev = estimate_ego_velocity(scan, cfg.ego, scan.frame);
      few_bins += ev.valid && ev.distinct_bins <= 3 ? 1 : 0;
      c.ego = ev;
      Ukf ukf(UkfConfig{}, kFull);
      ukf.reset(est, P);
      const UpdaterResult r = u.update(ukf, c);
      if (!r.attempted || !std::isfinite(r.nis)) continue;
      nis += r.nis;
      ++n;
    }
    EXPECT_GT(few_bins, 150);  // the cone reads at most 3 bins in most scans
    return nis / std::max(n, 1);
  };
  // THEN without the shared term the filter trusts the fit far more than its rounding allows (mean NIS 23 for
  // 3 dof), and with it, bin^2 / 12 over the bins read added to each axis, it does not. The term is the same on
  // every axis while the cone's rounding lies mostly along boresight, so it errs on the safe side (0.8).
  const double alone = mean_nis(false), shared = mean_nis(true);
  RecordProperty("nis_alone", std::to_string(alone));
  RecordProperty("nis_shared", std::to_string(shared));
  EXPECT_GT(alone, 10.0);
  EXPECT_LT(shared, 3.4);  // the upper end of 3 dof's 99% band for a mean over 200
  EXPECT_GT(shared, 0.3);
}

// The rounding biases the least squares in a steady motion: at 0.8 m/s through 0.285 m/s bins a forward cone
// reads mostly 0.856, so the least-squares forward speed comes out high. Read as intervals (each Doppler names
// the bin its radial velocity fell in), the points whose radial velocity crossed a bin edge pin the speed.
TEST(DopplerFit, ReadingEachDopplerAsItsBinRemovesMostOfTheRoundingsBias) {
  const double bin = 0.2853;
  std::mt19937 rng(41);
  DopplerConfig ls, ml;
  ls.bin_mps = ml.bin_mps = bin;
  ls.quantised_sigma_mps = 0.0;
  ml.quantised_sigma_mps = 0.03;
  Eigen::Vector3d bias_ls = Eigen::Vector3d::Zero(), bias_ml = Eigen::Vector3d::Zero();
  double rms_ls = 0.0, rms_ml = 0.0;
  const int scans = 200;
  for (int k = 0; k < scans; ++k) {
    // A platform at 0.78-0.82 m/s, a little sideways: the bins' edges fall differently in every scan
    const Eigen::Vector3d v(0.78 + 0.04 * (k % 5) / 4.0, 0.05, 0.0);
    RadarScan scan = quantised_cone_scan(v, bin, rng, 1.0, 0.25, 50);  // +-57 deg, +-14 deg
    scan.frame = static_cast<std::uint64_t>(k);
    const EgoVelocityResult a = estimate_ego_velocity(scan, ls, scan.frame);
    const EgoVelocityResult b = estimate_ego_velocity(scan, ml, scan.frame);
    ASSERT_TRUE(a.valid && b.valid);
    bias_ls += (a.v_radar - v) / scans;
    bias_ml += (b.v_radar - v) / scans;
    rms_ls += (a.v_radar - v).squaredNorm() / scans;
    rms_ml += (b.v_radar - v).squaredNorm() / scans;
  }
  RecordProperty("forward_bias_ls", std::to_string(bias_ls.x()));
  RecordProperty("forward_bias_ml", std::to_string(bias_ml.x()));
  std::printf("forward bias: least squares %+.4f m/s, bins read as intervals %+.4f m/s; rms error %.4f / %.4f m/s\n",
              bias_ls.x(), bias_ml.x(), std::sqrt(rms_ls), std::sqrt(rms_ml));
  EXPECT_GT(std::abs(bias_ls.x()), 0.02);                         // the rounding's bias: centimetres a second
  EXPECT_LT(std::abs(bias_ml.x()), 0.4 * std::abs(bias_ls.x()));  // most of it gone
  EXPECT_LT(rms_ml, rms_ls);
}

TEST(DopplerFit, TheIntervalFitIsTheLeastSquaresWherePointsAreExactAndStaysPutWhereNoStepHelps) {
  // Exact radial velocities on bin centres (e = 0 for every point): the likelihood is flat at its top there,
  // so the fit returns its start.
  std::vector<Eigen::Vector3d> u = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.6, 0.8, 0}};
  const Eigen::Vector3d v(0.5, -0.3, 0.1);
  std::vector<double> vr;
  for (const auto& x : u) vr.push_back(-x.dot(v));
  const std::vector<int> idx = {0, 1, 2, 3};
  EXPECT_LT((refine_quantised(u, vr, idx, 0.2, 0.03, v) - v).norm(), 1e-9);
  // Started 0.3 m/s off along x, it comes back inside every point's bin.
  const Eigen::Vector3d w = refine_quantised(u, vr, idx, 0.2, 0.03, v + Eigen::Vector3d(0.3, 0.0, 0.0));
  for (std::size_t i = 0; i < u.size(); ++i) EXPECT_LT(std::abs(vr[i] + u[i].dot(w)), 0.1 + 1e-6) << i;
}

TEST(DopplerFit, APointTheRoundingCannotExplainPullsOnlyWithoutTheOutlierTerm) {
  // Twelve points round exactly to their bins; a thirteenth reads 0.19 m/s off its true radial velocity, 4 sigma
  // past its bin's edge (inside the RANSAC's 0.2 m/s, as a return the real bag's fine bins do not explain).
  std::vector<Eigen::Vector3d> u;
  for (int i = 0; i < 12; ++i) {
    const double a = -0.9 + 0.15 * i;
    u.emplace_back(std::cos(a), std::sin(a), 0.05 * (i % 3 - 1));
    u.back().normalize();
  }
  u.emplace_back(1.0, 0.0, 0.0);
  const Eigen::Vector3d v(0.7, 0.1, 0.0);
  const double bin = 0.125;
  std::vector<double> vr;
  for (const auto& x : u) vr.push_back(bin * std::round(-x.dot(v) / bin));
  vr.back() = -u.back().dot(v) + 0.19;
  std::vector<int> idx(u.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  const Eigen::Vector3d pulled = refine_quantised(u, vr, idx, bin, 0.03, v, 0.0);
  const Eigen::Vector3d robust = refine_quantised(u, vr, idx, bin, 0.03, v, 1e-3);
  // The fit of the twelve alone is what the odd point should leave: with the term the fit stays there, without
  // it the odd point drags it to the edge of the good points' bins.
  const std::vector<int> good(idx.begin(), idx.end() - 1);
  const Eigen::Vector3d clean = refine_quantised(u, vr, good, bin, 0.03, v, 0.0);
  std::printf("pulled %.4f m/s from the good points' fit, robust %.4f\n", (pulled - clean).norm(),
              (robust - clean).norm());
  EXPECT_GT((pulled - clean).norm(), 0.005);
  EXPECT_LT((robust - clean).norm(), 0.3 * (pulled - clean).norm());
}

// A filter sure of a velocity 2 m/s off (a motion model set its position without it): the gate refuses every
// Doppler, and only the reset brings the velocity back.
TEST(DopplerVelocityUpdater, AVelocityTheGateKeepsRefusingIsResetFromAStrongFit) {
  std::mt19937 rng(17);
  const Eigen::Vector3d gyro(0.0, 0.0, 0.2);
  const NavState truth = nominal();
  NavState wandered = truth;
  wandered.v_world += Eigen::Vector3d(2.0, -0.5, 0.0);
  const StateCov tight = prior(kFull) * 1e-2;  // 5 mm/s velocity sigma
  const auto run = [&](DopplerVelocityUpdater& u, Ukf& ukf, int scans) {
    std::vector<UpdaterResult> rs;
    for (int i = 0; i < scans; ++i) {
      const RadarScan scan = doppler_scan(radar_velocity(truth, gyro), 0.03, rng);
      ScanContext c = context(&scan);
      c.imu_now.gyro = gyro;
      rs.push_back(u.update(ukf, c));
    }
    return rs;
  };
  DopplerUpdateConfig cfg;
  cfg.enabled = true;
  cfg.reset_after_gated = 0;  // never: locked out for good
  {
    DopplerVelocityUpdater u(cfg);
    Ukf ukf(UkfConfig{}, kFull);
    ukf.reset(wandered, tight);
    for (const auto& r : run(u, ukf, 20)) EXPECT_EQ(r.reason, "gated");
    EXPECT_EQ(u.gated_in_a_row(), 20);
    EXPECT_GT((ukf.state().v_world - truth.v_world).norm(), 1.9);
  }
  cfg.reset_after_gated = 5;
  {
    DopplerVelocityUpdater u(cfg);
    Ukf ukf(UkfConfig{}, kFull);
    ukf.reset(wandered, tight);
    const auto rs = run(u, ukf, 8);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(rs[i].reason, "gated") << i;
    EXPECT_TRUE(rs[5].accepted);
    EXPECT_EQ(rs[5].fallback, "velocity reset: the gate had refused it too often in a row");
    // After it the ordinary, gated update takes over, and passes.
    EXPECT_TRUE(rs[6].accepted && rs[7].accepted);
    EXPECT_TRUE(rs[6].fallback.empty());
    EXPECT_EQ(u.gated_in_a_row(), 0);
    EXPECT_LT((ukf.state().v_world - truth.v_world).norm(), 0.1);
    // Only the velocity block was forgotten: the position's sigma is as before.
    EXPECT_NEAR(ukf.covariance()(0, 0), tight(0, 0), 1e-12);
  }
  // A reset the pipeline asks for waits for a fit of reset_min_inliers points; a weaker fit is gated as usual.
  {
    DopplerVelocityUpdater u(cfg);
    Ukf ukf(UkfConfig{}, kFull);
    ukf.reset(wandered, tight);
    u.request_reset();
    RadarScan weak = doppler_scan(radar_velocity(truth, gyro), 0.03, rng);
    weak.detections.resize(10);
    ScanContext c = context(&weak);
    c.imu_now.gyro = gyro;
    const UpdaterResult r = u.update(ukf, c);
    EXPECT_EQ(r.reason, "gated");
    EXPECT_TRUE(r.fallback.empty());
    const auto rs = run(u, ukf, 1);
    EXPECT_TRUE(rs[0].accepted);
    EXPECT_EQ(rs[0].fallback, "velocity reset: the motion model was retired");
    EXPECT_LT((ukf.state().v_world - truth.v_world).norm(), 0.1);
  }
}

// Points on the walls, floor and posts of a 10 x 8 m room, body frame at the origin.
std::vector<Eigen::Vector3d> room(std::mt19937& rng) {
  std::uniform_real_distribution<double> x(-5.0, 5.0), y(-4.0, 4.0), z(-0.5, 2.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 150; ++i) {
    pts.push_back({x(rng), -4.0, z(rng)});
    pts.push_back({x(rng), 4.0, z(rng)});
    pts.push_back({5.0, y(rng), z(rng)});
    pts.push_back({-5.0, y(rng), z(rng)});
  }
  for (double px : {-2.0, 1.5, 3.0})
    for (double py : {-2.0, 2.5})
      for (int i = 0; i < 15; ++i) pts.push_back({px, py, z(rng)});
  return pts;
}

RadarScan scan_of(const std::vector<Eigen::Vector3d>& world, const Eigen::Isometry3d& T_world_radar) {
  RadarScan s;
  const Eigen::Isometry3d T_rw = T_world_radar.inverse();
  for (const auto& p : world) {
    RadarDetection d;
    d.p_radar = T_rw * p;
    d.snr_db = 20.0;
    s.detections.push_back(d);
  }
  return s;
}

// A scan's context for the registration: the previous pose at the origin, the extrinsic given.
ScanContext registration_context(const RadarScan& scan, const Eigen::Isometry3d& T_br) {
  ScanContext c = context(&scan);
  c.T_world_body_prev = Eigen::Isometry3d::Identity();
  c.T_body_radar = T_br;
  return c;
}

TEST(RegistrationUpdater, RecoversThePoseAgainstTheMapAndRefusesAnOutlier) {
  std::mt19937 rng(17);
  const std::vector<Eigen::Vector3d> world = room(rng);
  RegistrationConfig rc;
  rc.use_association = false;
  MatcherConfig mc;
  mc.keyframe_interval_s = 0.0;
  RegistrationUpdater u(rc, AssociationConfig{}, mc);
  const StateLayout L;  // the paper's state
  NavState truth;
  const Eigen::Isometry3d T_br = truth.T_body_radar();
  // The first scan seeds the map at the true pose.
  u.finish_scan(scan_of(world, truth.T_world_body() * T_br), truth.T_world_body(), T_br, false);
  // The platform moves; the prediction is 12 cm and 2 deg off, with a prior that covers it.
  truth.p_world = {0.4, 0.1, 0.0};
  truth.q_world_body = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0, 0, 0.1)));
  NavState est = truth;
  est.p_world += Eigen::Vector3d(0.1, -0.06, 0.02);
  est.q_world_body = truth.q_world_body * Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0, 0, deg_to_rad(2.0))));
  StateCov P = prior(L);
  P.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * 0.04 * 0.04;
  const RadarScan scan = scan_of(world, truth.T_world_body() * T_br);
  ScanContext c = registration_context(scan, T_br);
  Ukf ukf(UkfConfig{}, L);
  ukf.reset(est, P);
  const UpdaterResult r = u.update(ukf, c);
  ASSERT_TRUE(r.accepted) << r.reason << " NIS " << r.nis;
  EXPECT_EQ(r.dof, 6);
  EXPECT_LT((ukf.state().p_world - truth.p_world).norm(), 0.03);
  EXPECT_LT(rotation_angle(ukf.state().q_world_body.toRotationMatrix().transpose() *
                           truth.q_world_body.toRotationMatrix()),
            deg_to_rad(0.5));
  // The same scan against a filter that is sure of a pose 40 cm away: the match is refused by the gate.
  NavState sure = truth;
  sure.p_world += Eigen::Vector3d(0.4, 0.0, 0.0);
  ukf.reset(sure, prior(L) * 1e-4);
  const UpdaterResult o = u.update(ukf, c);
  EXPECT_FALSE(o.accepted);
  EXPECT_EQ(o.reason, "gated");
  // Too few points.
  RadarScan few = scan;
  few.detections.resize(2);
  c.scan = &few;
  EXPECT_EQ(u.update(ukf, c).reason, "too few points");
}

// A map laid 15 cm too high (the array's elevation bias climbs scan-to-map matching): without the map-height
// block the match pulls the world height up; with it, a filter sure of its height puts the step in the map
// frame's height and keeps its own, and the registration's own prediction (the map-frame pose) seeds the next
// keyframe at the map's height.
TEST(RegistrationUpdater, AMapThatClimbedMovesTheMapHeightNotTheWorldHeight) {
  std::mt19937 rng(23);
  const std::vector<Eigen::Vector3d> world = room(rng);
  RegistrationConfig rc;
  rc.use_association = false;
  rc.vertical_floor_m = 0.03;
  MatcherConfig mc;
  mc.keyframe_interval_s = 0.0;
  NavState truth;
  const Eigen::Isometry3d T_br = truth.T_body_radar();
  const double climb = 0.15;
  Eigen::Isometry3d T_map_world = Eigen::Isometry3d::Identity();
  T_map_world.translation().z() = climb;
  const RadarScan scan = scan_of(world, truth.T_world_body() * T_br);
  for (const bool block : {false, true}) {
    RegistrationUpdater u(rc, AssociationConfig{}, mc);
    // The map was laid from a pose that sat `climb` high in the map's frame.
    u.finish_scan(scan, T_map_world * truth.T_world_body(), T_br, false);
    const StateLayout L(false, false, false, false, block);
    StateCov P = prior(L);
    P(2, 2) = 0.01 * 0.01;  // the world height is known to 1 cm (a barometer, a level floor)
    if (block) P(L.offset(StateBlock::kMapHeight), L.offset(StateBlock::kMapHeight)) = 0.3 * 0.3;
    Ukf ukf(UkfConfig{}, L);
    ukf.reset(truth, P);
    ScanContext c = registration_context(scan, T_br);
    const UpdaterResult r = u.update(ukf, c);
    ASSERT_TRUE(r.accepted) << block << " " << r.reason << " NIS " << r.nis;
    if (!block) {
      // 1 cm of height prior against a 3 cm match: most of 15 cm lands in the world height.
      EXPECT_GT(ukf.state().p_world.z(), 0.01);
    } else {
      EXPECT_NEAR(ukf.state().p_world.z(), 0.0, 0.005);
      EXPECT_NEAR(ukf.state().map_height_m, climb, 0.02);
      EXPECT_NEAR(ukf.state().T_map_body().translation().z(), climb, 0.02);
    }
  }
}

TEST(RegistrationUpdater, FallsBackToAllPointsWhenTheAssociationStarves) {
  // GIVEN the room seen twice by a sparse radar (every 8th point: 80), and a prediction 10 cm off along the
  // radar's axis: the association's forward gate (|dx| within 5 cm of the predicted motion) then rejects most pairs
  std::mt19937 rng(23);
  std::vector<Eigen::Vector3d> world;
  const std::vector<Eigen::Vector3d> dense = room(rng);
  for (std::size_t i = 0; i < dense.size(); i += 8) world.push_back(dense[i]);
  MatcherConfig mc;
  mc.keyframe_interval_s = 0.0;
  const StateLayout L;
  NavState truth;
  const Eigen::Isometry3d T_br = truth.T_body_radar();
  const RadarScan mapped = scan_of(dense, truth.T_world_body() * T_br);  // the map: many scans' points
  const RadarScan first = scan_of(world, truth.T_world_body() * T_br);
  truth.p_world = {0.3, 0.0, 0.0};
  NavState est = truth;
  est.p_world += Eigen::Vector3d(0.1, 0.0, 0.0);
  StateCov P = prior(L);
  P.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * 0.15 * 0.15;
  const RadarScan scan = scan_of(world, truth.T_world_body() * T_br);
  ScanContext c = registration_context(scan, T_br);
  const auto run = [&](const RegistrationConfig& rc) {
    RegistrationUpdater u(rc, AssociationConfig{}, mc);
    u.finish_scan(mapped, Eigen::Isometry3d::Identity(), T_br, false);
    u.finish_scan(first, Eigen::Isometry3d::Identity(), T_br, false);  // the scan to associate with
    Ukf ukf(UkfConfig{}, L);
    ukf.reset(est, P);
    const UpdaterResult r = u.update(ukf, c);
    return std::make_tuple(r, u.matches().size(), (ukf.state().p_world - truth.p_world).norm());
  };
  RegistrationConfig strict;  // the fallback off
  strict.fallback_min_points = 0;
  strict.fallback_min_spread_m = 0.0;
  RegistrationConfig starved = strict;
  starved.fallback_min_points = 40;
  // WHEN registered on the associated points alone
  const auto [r0, matched, err0] = run(strict);
  ASSERT_LT(matched, 40u) << "the prediction error should starve the association";
  EXPECT_TRUE(r0.fallback.empty());
  // THEN with the fallback the scan is matched with all its points, says so, and recovers the pose
  const auto [r1, matched1, err1] = run(starved);
  EXPECT_EQ(matched1, matched);  // the association itself is unchanged
  EXPECT_EQ(r1.fallback, "too few associated points: all points");
  ASSERT_TRUE(r1.accepted) << r1.reason;
  EXPECT_LT(err1, 0.03);
  EXPECT_LT(err1, 0.5 * err0 + 1e-9) << "all points should fix the pose better than the starved set";
  // AND a gate three times wider lets the 10 cm through: the association again, with enough pairs
  RegistrationConfig wider = starved;
  wider.fallback_gate_scale = 3.0;
  const auto [r2, matched2, err2] = run(wider);
  EXPECT_EQ(r2.fallback, "too few associated points: wider gate");
  EXPECT_GE(matched2, 40u);
  ASSERT_TRUE(r2.accepted) << r2.reason;
  EXPECT_LT(err2, 0.03);
}

TEST(RegistrationUpdater, WeakPointSetsAreTooFewOrSpreadAlongOneLine) {
  RegistrationConfig c;
  c.fallback_min_points = 10;
  c.fallback_min_spread_m = 0.5;
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> grid, wall, few;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) grid.push_back({0.5 * i, 0.5 * j, 0.0});
  for (int i = 0; i < 36; ++i) wall.push_back({0.2 * i, 3.0 + 0.01 * (i % 3), 0.1 * (i % 5)});
  for (int i = 0; i < 9; ++i) few.push_back(grid[static_cast<std::size_t>(4 * i)]);
  EXPECT_EQ(weak_point_set(grid, level, c), WeakPointSet::kNo);
  EXPECT_EQ(weak_point_set(few, level, c), WeakPointSet::kTooFew);
  EXPECT_EQ(weak_point_set(wall, level, c), WeakPointSet::kBadlySpread);
  // The spread is taken level in the world: a body pitched 90 deg sees the grid's x axis as vertical, so its
  // horizontal footprint is one line.
  const Eigen::Matrix3d pitched = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_EQ(weak_point_set(grid, pitched, c), WeakPointSet::kBadlySpread);
  c.fallback_min_spread_m = 0.0;
  c.fallback_min_points = 0;
  EXPECT_EQ(weak_point_set(wall, level, c), WeakPointSet::kNo);
  EXPECT_EQ(weak_point_set({}, level, c), WeakPointSet::kNo);
  EXPECT_EQ(fallback_reason(WeakPointSet::kNo, false), "");
  EXPECT_EQ(fallback_reason(WeakPointSet::kBadlySpread, true), "associated points badly spread: wider gate");
}

TEST(HealthMonitor, CountsFallbacksByReason) {
  HealthMonitor h;
  UpdaterResult r = refused("registration", "not converged");
  r.fallback = "too few associated points: all points";
  h.add(r);
  r = refused("registration", "gated");
  h.add(r);
  r.accepted = true;
  r.reason = {};
  r.fallback = "associated points badly spread: wider gate";
  h.add(r);
  h.add(not_attempted("registration"));
  const HealthReport rep = h.report();
  ASSERT_EQ(rep.updaters.size(), 1u);
  const UpdaterHealth& u = rep.updaters[0];
  EXPECT_EQ(u.attempted, 3);
  EXPECT_EQ(u.accepted, 1);
  EXPECT_EQ(u.fallbacks.at("too few associated points: all points"), 1);
  EXPECT_EQ(u.fallbacks.at("associated points badly spread: wider gate"), 1);
  EXPECT_EQ(u.fallbacks.size(), 2u);
}

TEST(HealthMonitor, FlagsAnInconsistentNoiseModelAndABlowUp) {
  // GIVEN gravity readings whose noise is 3x what the updater assumes
  std::mt19937 rng(19);
  const NavState est = nominal();
  const StateCov P = prior(kFull);
  HealthMonitor honest, optimistic;
  GravityUpdateConfig cfg;
  GravityUpdateConfig wrong = cfg;
  wrong.sigma_mps2 = cfg.sigma_mps2 / 3.0;
  for (int i = 0; i < 300; ++i) {
    const NavState truth = draw(est, P, kFull, rng);
    std::mt19937 r1(static_cast<unsigned>(100 + i)), r2(static_cast<unsigned>(100 + i));
    honest.add(gravity_trial(truth, est, P, r1, cfg));
    // the data's noise is cfg's, the model's is wrong's
    Ukf ukf(UkfConfig{}, kFull);
    ukf.reset(est, P);
    ScanContext c = context();
    c.imu_mean.gyro = truth.b_g;
    c.imu_mean.accel =
        truth.q_world_body.conjugate() * Eigen::Vector3d(0, 0, 9.81) + truth.b_a + noise3(r2, cfg.sigma_mps2);
    optimistic.add(GravityUpdater(wrong).update(ukf, c));
  }
  // THEN only the mis-modelled one is flagged, and it says which updater
  EXPECT_FALSE(honest.report().nis_flag);
  const HealthReport bad = optimistic.report();
  EXPECT_TRUE(bad.nis_flag);
  ASSERT_EQ(bad.warnings.size(), 1u);
  EXPECT_NE(bad.warnings[0].find("gravity"), std::string::npos);
  // A filter whose position sigma passes the limit is diverged, at that scan.
  HealthMonitor m(HealthConfig{});
  Ukf ukf(UkfConfig{}, kFull);
  ukf.reset(est, P);
  m.check(ukf, 1'000'000'000);
  EXPECT_FALSE(m.report().diverged);
  StateCov big = P;
  big(0, 0) = 400.0;
  ukf.reset(est, big);
  m.check(ukf, 2'000'000'000);
  EXPECT_TRUE(m.report().diverged);
  EXPECT_EQ(m.report().diverged_at, 2'000'000'000);
}

}  // namespace
}  // namespace mrio
