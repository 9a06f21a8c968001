// The pipeline under bad input: reported and survived, never a crash or a NaN pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include "estimator/config_schema.hpp"
#include "estimator/error.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/runner.hpp"
#include "estimator/text_io.hpp"
#include "sim/scenario.hpp"

namespace mrio {
namespace {

Dataset short_run() {
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  s.duration_s = 6.0;
  return sim::simulate(s, 2).dataset;
}

void expect_all_finite(const std::vector<PoseEstimate>& poses) {
  for (const auto& p : poses) {
    ASSERT_TRUE(p.T_world_body.matrix().allFinite()) << "t=" << p.t;
    ASSERT_TRUE(p.covariance.allFinite()) << "t=" << p.t;
  }
}

TEST(Pipeline, SurvivesAndReportsBadInput) {
  // GIVEN a clean simulated run, corrupted: NaN points, an empty scan, a scan going back in time,
  // a 0.3 s IMU gap, NaN IMU samples and an IMU sample from the past
  const Dataset ds = short_run();
  OdometryPipeline pipe(config_for(ds, "milli-rio"));
  std::vector<PoseEstimate> poses;
  std::size_t i = 0;
  const TimeNs gap_from = ds.imu[400].t, gap_to = ds.imu[460].t;
  for (std::size_t k = 0; k < ds.radar.size(); ++k) {
    while (i < ds.imu.size() && ds.imu[i].t <= ds.radar[k].t) {
      ImuSample s = ds.imu[i++];
      if (s.t > gap_from && s.t < gap_to) continue;
      if (i % 97 == 0) s.gyro.x() = std::nan("");
      pipe.feed_imu(s);
      if (i == 700) pipe.feed_imu(ds.imu[10]);  // far in the past
    }
    RadarScan scan = ds.radar[k];
    if (k == 30) scan.detections.clear();
    if (k % 10 == 5 && !scan.detections.empty()) scan.detections[0].p_radar.y() = std::nan("");
    if (k % 17 == 3 && scan.detections.size() > 1) scan.detections[1].snr_db = INFINITY;
    for (auto& p : pipe.feed_radar(scan)) poses.push_back(p);
    if (k == 50) {
      RadarScan old = ds.radar[40];  // time going backwards
      for (auto& p : pipe.feed_radar(old)) poses.push_back(p);
    }
  }
  for (auto& p : pipe.flush()) poses.push_back(p);
  // THEN every good scan gave a finite pose and every fault was counted
  expect_all_finite(poses);
  EXPECT_EQ(poses.size(), ds.radar.size());
  const PipelineStats& st = pipe.stats();
  EXPECT_EQ(st.out_of_order_scans, 1);
  EXPECT_GE(st.empty_scans, 1);
  EXPECT_GE(st.non_finite_points, static_cast<int>(ds.radar.size() / 10));
  EXPECT_GE(st.non_finite_imu, 5);
  EXPECT_EQ(st.imu_gaps, 1);
  EXPECT_GE(st.out_of_order_imu, 1);
}

// RMS of the estimate's height change against the ground truth's since the first scan (the estimate's world
// starts at the first pose, level by gravity, so its z axis is the truth's).
double height_rmse(const Dataset& ds, const RunResult& r) {
  double s = 0.0, z0 = 0.0, g0 = 0.0;
  int n = 0;
  for (const StampedPose& p : r.estimate) {
    const std::optional<StampedPose> g = ds.groundtruth->interpolate(p.t);
    if (!g) continue;  // a scan stamped before the truth starts
    if (n++ == 0) z0 = p.p_world.z(), g0 = g->p_world.z();
    const double dz = (p.p_world.z() - z0) - (g->p_world.z() - g0);
    s += dz * dz;
  }
  return std::sqrt(s / n);
}

TEST(Pipeline, BarometerHoldsTheHeightWhereTheDataHasOne) {
  // GIVEN the 10 m, 25 s lab circle with a barometer (the real bag's: 51 Hz, 0.92 m a sample, 1 Pa steps,
  // drifting). On default_fast (10 s) its noise costs more height than it saves (12 cm RMS against 7); here it pays.
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/t1_lab_circle.yaml");
  s.baro.enabled = true;
  const Dataset ds = sim::simulate(s, 2).dataset;
  ASSERT_GT(ds.baro.size(), 100u);
  Dataset without = ds;
  without.baro.clear();
  // WHEN the Doppler + IMU core (whose height only the accelerometer holds) runs with and without it
  const RunResult with_baro = run_dataset(ds, config_for(ds, "doppler-imu"));
  const RunResult no_baro = run_dataset(without, config_for(without, "doppler-imu"));
  // THEN only the run with a barometer has its bias in the state and takes its update on (nearly) every scan
  EXPECT_TRUE(with_baro.layout.has(StateBlock::kBaroBias));
  EXPECT_FALSE(no_baro.layout.has(StateBlock::kBaroBias));
  EXPECT_GT(with_baro.stats.baro_updates, static_cast<int>(ds.radar.size()) * 9 / 10);
  EXPECT_EQ(no_baro.stats.baro_updates, 0);
  // AND its height error is a fraction of the one without
  const double z_with = height_rmse(ds, with_baro), z_without = height_rmse(ds, no_baro);
  std::printf("height RMSE: %.3f m with the barometer, %.3f m without\n", z_with, z_without);
  EXPECT_LT(z_with, 0.5 * z_without);
  EXPECT_LT(z_with, 0.25);
  // AND bad barometer samples are counted and dropped, the run goes on
  OdometryPipeline pipe(config_for(ds, "doppler-imu"));
  std::vector<PoseEstimate> poses;
  std::size_t i = 0, b = 0;
  for (const RadarScan& scan : ds.radar) {
    while (i < ds.imu.size() && ds.imu[i].t <= scan.t) pipe.feed_imu(ds.imu[i++]);
    while (b < ds.baro.size() && ds.baro[b].t <= scan.t) {
      BaroSample m = ds.baro[b++];
      if (b % 50 == 0) m.pressure_pa = std::nan("");
      if (b % 77 == 0) m.pressure_pa = -1.0;
      pipe.feed_baro(m);
      if (b == 300) pipe.feed_baro(ds.baro[10]);  // from the past
    }
    for (auto& p : pipe.feed_radar(scan)) poses.push_back(p);
  }
  for (auto& p : pipe.flush()) poses.push_back(p);
  expect_all_finite(poses);
  EXPECT_EQ(poses.size(), ds.radar.size());
  EXPECT_EQ(pipe.stats().out_of_order_baro, 1);
  EXPECT_GE(pipe.stats().non_finite_baro, static_cast<int>(ds.baro.size() / 50));
}

TEST(Pipeline, TheFloorHoldsTheHeightWhereNothingElseDoes) {
  // GIVEN the 25 s lab circle with 0.1 m/s^2 added to every accelerometer's vertical reading (a bias the radar
  // variants do not estimate: it lifts the velocity, and with it the height), run by the constant-velocity
  // variant (no learned model's vertical) with the map height free to follow the registration (a random walk of
  // 1 m/sqrt(m): the registration says nothing about the world's height)
  Dataset ds =
      sim::simulate(sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/t1_lab_circle.yaml"), 2).dataset;
  for (ImuSample& s : ds.imu) s.accel.z() += 0.1;
  PipelineConfig on = config_for(ds, "cv"), off = on;
  on.state.map_height_random_walk = off.state.map_height_random_walk = 1.0;
  // WHEN it runs with the floor update and without it
  off.floor.enabled = false;
  const RunResult with_floor = run_dataset(ds, on), without = run_dataset(ds, off);
  // THEN only the first has the floor in its state, located within a few decimetres of the lab's floor (the body
  // starts 0.5 m above it; the band's mean sits above the floor by the wall feet and low objects in it)
  ASSERT_TRUE(with_floor.layout.has(StateBlock::kFloorHeight));
  EXPECT_FALSE(without.layout.has(StateBlock::kFloorHeight));
  EXPECT_GT(with_floor.final_state.floor_height_m, -0.6);
  EXPECT_LT(with_floor.final_state.floor_height_m, -0.2);
  const auto h = std::find_if(with_floor.health.updaters.begin(), with_floor.health.updaters.end(),
                              [](const UpdaterHealth& u) { return u.name == "floor"; });
  ASSERT_NE(h, with_floor.health.updaters.end());
  EXPECT_GT(h->accepted, static_cast<int>(ds.radar.size()) / 2);
  // AND the height stays within centimetres where without it the bias carries it away by metres
  const double z_on = height_rmse(ds, with_floor), z_off = height_rmse(ds, without);
  std::printf("height RMSE: %.3f m with the floor, %.3f m without\n", z_on, z_off);
  EXPECT_LT(z_on, 0.1);
  EXPECT_GT(z_off, 10.0 * z_on);
}

// Height RMSE summed over seeds 101-404 of `s`, run by milli-rio as it ships (first) and with `change` (second);
// each seed's pair is printed under the two names.
std::pair<double, double> height_rmse_over_seeds(sim::Scenario s, const std::function<void(PipelineConfig&)>& change,
                                                 const char* shipped, const char* changed) {
  double sum_shipped = 0.0, sum_changed = 0.0;
  for (const std::uint64_t seed : {101, 202, 303, 404}) {
    s.seed = seed;
    const Dataset ds = sim::simulate(s, 2).dataset;
    PipelineConfig a = config_for(ds, "milli-rio"), b = a;
    change(b);
    const double za = height_rmse(ds, run_dataset(ds, a)), zb = height_rmse(ds, run_dataset(ds, b));
    std::printf("seed %d: height RMSE %.3f m %s, %.3f m %s\n", static_cast<int>(seed), za, shipped, zb, changed);
    sum_shipped += za;
    sum_changed += zb;
  }
  return {sum_shipped, sum_changed};
}

TEST(Pipeline, OnARampTheFloorFollowsTheSlopeTheBodyRidesOn) {
  // GIVEN the tuning set's hump corridor over its first hump: 4 m level, 8 m up at 8% (0.64 m), 4 m on top,
  // 8 m down, 2 m level, at 0.7 m/s, simulated with four seeds and run by milli-rio (whose learned model rides
  // on the floor)
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/tuning/lt5_ramp_hump.yaml");
  s.duration_s = 38.0;
  ASSERT_TRUE(PipelineConfig{}.state.floor_follows_slope);
  // WHEN its floor follows the slope the body's attitude says, and when it is held level (its random walk alone)
  const auto [follow, level] = height_rmse_over_seeds(
      s, [](PipelineConfig& c) { c.state.floor_follows_slope = false; }, "following the slope", "held level");
  // THEN the floor held level keeps the body, which rides on it, down while it climbs: following the slope takes
  // a quarter or more of the height error away (nine tenths on these seeds)
  EXPECT_LT(follow, 0.75 * level);
}

TEST(Pipeline, ABodyRidingItsFloorKeepsItsHeightOnALevelRun) {
  // GIVEN the 25 s lab circle on its level floor, simulated with four seeds and run by milli-rio (whose learned
  // model rides on the floor), where the floor's band of returns holds wall feet and low objects whose share
  // changes as the view turns
  const sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/t1_lab_circle.yaml");
  ASSERT_TRUE(PipelineConfig{}.state.ride_on_floor);
  // WHEN the body's height moves with the floor's, and when it moves by the velocity's vertical (the floor's
  // band then measuring it against the floor)
  const auto [ride, free] = height_rmse_over_seeds(
      s, [](PipelineConfig& c) { c.state.ride_on_floor = false; }, "riding the floor", "free");
  // THEN riding takes half or more of the height error away (about three quarters on these seeds)
  EXPECT_LT(ride, 0.5 * free);
}

TEST(Pipeline, ToleratesScansAndImuSlightlyOutOfOrder) {
  // Radar scans arrive before the IMU that covers them (as a live radar may): same poses as in order.
  const Dataset ds = short_run();
  const RunResult ordered = run_dataset(ds, config_for(ds, "milli-rio"));
  OdometryPipeline pipe(config_for(ds, "milli-rio"));
  std::vector<PoseEstimate> poses;
  std::size_t i = 0;
  for (const auto& scan : ds.radar) {
    for (auto& p : pipe.feed_radar(scan)) poses.push_back(p);  // before its IMU
    while (i < ds.imu.size() && ds.imu[i].t <= scan.t) pipe.feed_imu(ds.imu[i++]);
  }
  while (i < ds.imu.size()) pipe.feed_imu(ds.imu[i++]);
  for (auto& p : pipe.flush()) poses.push_back(p);
  ASSERT_EQ(poses.size(), ordered.poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_LT((poses[k].T_world_body.translation() - ordered.poses[k].T_world_body.translation()).norm(), 1e-9);
  }
}

TEST(Pipeline, ARegistrationThatAlwaysFallsBackIsTheNoAssociationAblationAndSaysSo) {
  // GIVEN milli-rio whose fallback threshold no association reaches, and the all-points ablation
  const Dataset ds = short_run();
  PipelineConfig always = config_for(ds, "milli-rio");
  always.registration.fallback_min_points = 1000;
  const RunResult fell_back = run_dataset(ds, always);
  const RunResult all_points = run_dataset(ds, config_for(ds, "no-association"));
  // THEN every scan is matched with all its points, so the poses are the ablation's, bit for bit
  ASSERT_EQ(fell_back.poses.size(), all_points.poses.size());
  for (std::size_t k = 0; k < fell_back.poses.size(); ++k)
    ASSERT_TRUE(fell_back.poses[k].T_world_body.isApprox(all_points.poses[k].T_world_body, 0.0)) << "scan " << k;
  // AND the health report counts a fallback on every registration attempt, and none in the ablation
  const auto registration = [](const HealthReport& h) {
    for (const auto& u : h.updaters)
      if (u.name == "registration") return u;
    ADD_FAILURE() << "no registration in the health report";
    return UpdaterHealth{};
  };
  const UpdaterHealth r = registration(fell_back.health);
  ASSERT_GT(r.attempted, 20);
  ASSERT_EQ(r.fallbacks.size(), 1u);
  EXPECT_EQ(r.fallbacks.at("too few associated points: all points"), r.attempted);
  EXPECT_TRUE(registration(all_points.health).fallbacks.empty());
  // AND the association itself still ran and is reported
  EXPECT_GT(fell_back.association.matches_per_frame, 0.0);
}

TEST(Pipeline, TheGravityUpdateWidensByTheFiltersOwnAcceleration) {
  // GIVEN a run that starts, turns and stops, with the gravity update's acceleration window off and on
  const Dataset ds = short_run();
  PipelineConfig off = config_for(ds, "milli-rio");
  off.gravity.acceleration_window_s = 0.0;
  PipelineConfig on = off;
  on.gravity.acceleration_window_s = 0.5;
  const auto gravity = [&](const PipelineConfig& c) {
    for (const auto& u : run_dataset(ds, c).health.updaters)
      if (u.name == "gravity") return u;
    ADD_FAILURE() << "no gravity in the health report";
    return UpdaterHealth{};
  };
  const UpdaterHealth g_off = gravity(off), g_on = gravity(on);
  // THEN the pipeline hands the update the acceleration its velocities show: the readings taken while the
  // platform accelerates are no longer surprises (the NIS mean falls) and fewer are refused
  ASSERT_EQ(g_on.attempted, g_off.attempted);
  EXPECT_LT(g_on.nis_mean(), 0.9 * g_off.nis_mean());
  EXPECT_GE(g_on.accepted, g_off.accepted);
}

TEST(Pipeline, TheMapHeightIsAStateWhereTheVariantRegisters) {
  // GIVEN the default configuration of every variant on one run
  const Dataset ds = short_run();
  for (const std::string v : {"milli-rio", "milli-rio-doppler", "icp", "cv", "no-association", "doppler-imu"}) {
    const RunResult r = run_dataset(ds, config_for(ds, v));
    const bool registers = v != "doppler-imu";
    // THEN the block is in the state exactly where there is a map to float, and the matches move it
    EXPECT_EQ(r.layout.has(StateBlock::kMapHeight), registers) << v;
    EXPECT_FALSE(r.layout.has(StateBlock::kMapClimb)) << v;  // off by default
    if (registers) {
      EXPECT_NE(r.final_state.map_height_m, 0.0) << v;
    }
  }
  // AND switched off, milli-rio runs the state without it
  PipelineConfig off = config_for(ds, "milli-rio");
  off.state.map_height = false;
  EXPECT_FALSE(run_dataset(ds, off).layout.has(StateBlock::kMapHeight));
  // AND the climb comes only with the height
  PipelineConfig climb = config_for(ds, "milli-rio");
  climb.state.map_climb = true;
  EXPECT_TRUE(run_dataset(ds, climb).layout.has(StateBlock::kMapClimb));
  climb.state.map_height = false;
  EXPECT_FALSE(run_dataset(ds, climb).layout.has(StateBlock::kMapClimb));
}

TEST(PipelineConfigYaml, WrittenConfigReadsBackAndBadKeysAreNamed) {
  PipelineConfig c = variant_config("icp");
  c.doppler.enabled = true;
  c.association.d_tau = 0.55;
  c.noise.acceleration_density = 0.35;
  c.noise.imu_velocity_density = 0.22;
  c.imu_velocity = false;
  c.matcher.ndt_min_points_per_cell = 5;
  c.standstill.enabled = false;
  c.standstill.max_yaw_rate_radps = 0.03;
  c.learned_velocity.enabled = false;
  c.learned_velocity.sigma_mps = 0.07;
  c.noise.initial_yaw_sigma = 0.002;
  const std::string dir = std::string(MRIO_BINARY_DIR) + "/test_pipeline_config";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/c.yaml");
    f << pipeline_config_yaml(c);
  }
  const PipelineConfig back = read_pipeline_config(dir + "/c.yaml");
  EXPECT_EQ(pipeline_config_yaml(back), pipeline_config_yaml(c));
  EXPECT_EQ(back.matcher.type, MatcherType::kIcp);
  EXPECT_TRUE(back.doppler.enabled);
  EXPECT_FALSE(back.imu_velocity);
  EXPECT_EQ(back.matcher.ndt_min_points_per_cell, 5);
  EXPECT_DOUBLE_EQ(back.noise.imu_velocity_density, 0.22);
  EXPECT_FALSE(back.standstill.enabled);
  EXPECT_DOUBLE_EQ(back.standstill.max_yaw_rate_radps, 0.03);
  EXPECT_FALSE(back.learned_velocity.enabled);
  EXPECT_DOUBLE_EQ(back.learned_velocity.sigma_mps, 0.07);
  EXPECT_DOUBLE_EQ(back.noise.initial_yaw_sigma, 0.002);
  std::ofstream(dir + "/bad.yaml") << "association:\n  d_tua: 0.5\nmatcher: {type: kd, ndt_min_points_per_cell: 2}\n"
                                      "noise:\n  imu_velocity_density: -0.1\n"
                                      "standstill: {min_fraction: 1.5, velocity_sigma_mps: 0}\n"
                                      "pipeline: {learned_velocity_sigma_mps: -1}\n"
                                      "? [ukf]\n: 1\n";
  try {
    read_pipeline_config(dir + "/bad.yaml");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.yaml:2: 'association.d_tua': unknown key"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:3: 'matcher.type': 'kd' is not ndt or icp"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:3: 'matcher.ndt_min_points_per_cell': must be >= 3"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:5: 'noise.imu_velocity_density': must be >= 0"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:6: 'standstill.min_fraction': must be in (0, 1]"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:6: 'standstill.velocity_sigma_mps': must be > 0"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:7: 'pipeline.learned_velocity_sigma_mps': must be > 0"), std::string::npos) << m;
    // A key that is a list escaped as yaml-cpp's "bad conversion" without the file.
    EXPECT_NE(m.find("bad.yaml:8: '(key)': a key must be a plain name"), std::string::npos) << m;
  }
}

// Hostile YAML (docs/reliability.md): nesting and alias expansion beyond the limits are refused with the
// file and line, before any reader recurses into them; ordinary nesting is not.
TEST(PipelineConfigYaml, RefusesNestingAndAliasExpansionBeyondTheLimits) {
  const auto message = [](const std::string& text) {
    try {
      (void)read_pipeline_config_text(text, "hostile.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const auto nested = [](int depth) {
    return "association: " + std::string(static_cast<std::size_t>(depth), '[') + "1" +
           std::string(static_cast<std::size_t>(depth), ']') + "\n";
  };
  EXPECT_NE(message(nested(20)).find("hostile.yaml:1: 'association': expected a mapping of keys"), std::string::npos);
  EXPECT_NE(message(nested(40)).find("hostile.yaml:1: nested deeper than 32 levels"), std::string::npos);
  EXPECT_NE(message(nested(100000)).find("hostile.yaml:"), std::string::npos);  // no stack overflow
  // Ten levels of ten aliases each: 1e10 nodes when expanded, 200 bytes of text.
  std::string laughs = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 10; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + prev;
    for (int k = 1; k < 10; ++k) laughs += ", " + prev;
    laughs += "]\n";
  }
  EXPECT_NE(message(laughs).find("more than 1000000 nodes (aliases expanding?)"), std::string::npos);
}

TEST(ConfigSchema, EveryKeyIsWrittenReadBackAndDocumented) {
  // Every key of the schema appears once in the written YAML, and reading a changed value back changes
  // exactly that key: the table, not a hand-written list, drives the reader and the writer.
  const PipelineConfig d;
  const std::string yaml = pipeline_config_yaml(d);
  std::set<std::string> paths;
  for (const ConfigKey& k : pipeline_config_schema()) {
    EXPECT_TRUE(paths.insert(k.path()).second) << "spelled twice: " << k.path();
    EXPECT_FALSE(k.doc.empty() && k.unit.empty() && k.type == ConfigType::kDouble && k.key.find("initial") == std::string::npos)
        << k.path() << " has neither a unit nor a doc";
    std::string value;
    switch (k.type) {
      case ConfigType::kBool: value = k.get(d) == "true" ? "false" : "true"; break;
      case ConfigType::kInt: value = std::to_string(std::stoi(k.get(d)) + 1); break;
      case ConfigType::kDouble: value = std::isfinite(k.max) ? "0.5" : "3.25"; break;
      case ConfigType::kString: value = "other.mrio"; break;
      case ConfigType::kChoice: value = k.choices.back() == k.get(d) ? k.choices.front() : k.choices.back(); break;
    }
    if (k.type == ConfigType::kDouble && k.min > 3.25) value = "1e6";
    const PipelineConfig c = read_pipeline_config_text(k.section + ":\n  " + k.key + ": " + value + "\n", "t.yaml", d);
    EXPECT_EQ(k.get(c), k.type == ConfigType::kDouble ? format_double(std::stod(value)) : value) << k.path();
    int changed = 0;
    for (const ConfigKey& o : pipeline_config_schema()) changed += o.get(c) != o.get(d) ? 1 : 0;
    EXPECT_EQ(changed, 1) << k.path();
  }
  // The reference page is the schema's: regenerate it with `mrio config --markdown > docs/pipeline-config.md`.
  std::ifstream f(std::string(MRIO_SOURCE_DIR) + "/docs/pipeline-config.md");
  const std::string doc{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  EXPECT_EQ(doc, pipeline_config_markdown()) << "docs/pipeline-config.md is stale";
}

TEST(Pipeline, DatasetNoiseIsADefaultThatTheUsersConfigOverrides) {
  // The dataset's IMU noise comes first, the user's config on top (a sweep over noise keys must change them).
  Dataset ds;
  ds.info.imu.gyroscope_noise_density = 2e-4;
  ds.info.imu.accelerometer_random_walk = 3e-3;
  const PipelineConfig from_dataset = dataset_config(ds);
  EXPECT_DOUBLE_EQ(from_dataset.noise.gyro_noise_density, 2e-4);
  EXPECT_DOUBLE_EQ(from_dataset.state.accel_bias_random_walk, 3e-3);
  const PipelineConfig user =
      variant_config("milli-rio", read_pipeline_config_text("noise: {gyro_noise_density: 0.001}\n", "u.yaml", from_dataset));
  EXPECT_DOUBLE_EQ(user.noise.gyro_noise_density, 0.001);
  EXPECT_DOUBLE_EQ(user.state.accel_bias_random_walk, 3e-3);
}

RadarScan doppler_scan(std::initializer_list<double> doppler_mps) {
  RadarScan scan;
  for (double v : doppler_mps) {
    RadarDetection d;
    d.p_radar = Eigen::Vector3d(2.0, 0.1 * static_cast<double>(scan.detections.size()), 0.0);
    d.doppler_mps = v;
    scan.detections.push_back(d);
  }
  return scan;
}

TEST(DopplerBin, IsLearntFromTheScansAsTheyComeWhateverTheOrder) {
  // GIVEN scans whose Doppler comes in whole bins of 0.125 m/s (the real bag's), the first without a 1-bin value
  DopplerBinTracker t;
  EXPECT_TRUE(std::isnan(t.bin_mps()));
  t.add(doppler_scan({0.0, 0.25, -0.75}));
  EXPECT_DOUBLE_EQ(t.bin_mps(), 0.25);  // what it has seen so far
  t.add(doppler_scan({0.125, -0.375, 1.0}));
  // THEN the bin is the smallest non-zero |Doppler|, every earlier value a whole multiple of it
  EXPECT_DOUBLE_EQ(t.bin_mps(), 0.125);
  t.add(doppler_scan({0.125, -0.375, 1.0}));  // a rewound filter feeds a scan again: nothing changes
  EXPECT_DOUBLE_EQ(t.bin_mps(), 0.125);
  // AND a value that is no whole bin leaves it unknown (no smaller value can make -0.33 whole again)
  t.add(doppler_scan({-0.33}));
  EXPECT_TRUE(std::isnan(t.bin_mps()));
  t.add(doppler_scan({0.125}));
  EXPECT_TRUE(std::isnan(t.bin_mps()));
  // AND two values that are not multiples of each other wait for the bin that divides both (3 and 4 bins)
  DopplerBinTracker u;
  u.add(doppler_scan({0.375, -0.5}));
  EXPECT_TRUE(std::isnan(u.bin_mps()));
  u.add(doppler_scan({0.125}));
  EXPECT_DOUBLE_EQ(u.bin_mps(), 0.125);
  // AND a stream of ever new values (no quantisation) is given up on
  DopplerBinTracker w;
  for (int k = 0; k < 5000; ++k) w.add(doppler_scan({0.1 + 1e-4 * k}));
  EXPECT_TRUE(std::isnan(w.bin_mps()));
  // AND a dataset's bin is its dataset.yaml's, else its scans' (what mrio stats reports)
  Dataset ds;
  ds.radar = {doppler_scan({0.25, 0.125}), doppler_scan({-0.5})};
  bool inferred = false;
  EXPECT_DOUBLE_EQ(doppler_bin_mps(ds, &inferred), 0.125);
  EXPECT_TRUE(inferred);
  ds.info.radar.radial_velocity_resolution_mps = 0.2853;
  EXPECT_DOUBLE_EQ(doppler_bin_mps(ds, &inferred), 0.2853);
  EXPECT_FALSE(inferred);
}

TEST(DopplerBin, TheFitsNoiseFloorIsTheBinsQuantisationBinOverRootTwelve) {
  DopplerConfig c;
  DopplerBinTracker t;
  // Unknown bin: the configured floor.
  EXPECT_DOUBLE_EQ(with_quantisation_floor(c, t).sigma_floor_mps, c.sigma_floor_mps);
  t.add(doppler_scan({0.125, 0.25}));
  EXPECT_DOUBLE_EQ(with_quantisation_floor(c, t).sigma_floor_mps, 0.125 / std::sqrt(12.0));  // 0.036 m/s
  // The config's bin (dataset.yaml's, the .cfg's) comes before the learnt one: the shipped .cfg's 0.2853 m/s.
  c.bin_mps = 0.2853;
  EXPECT_NEAR(with_quantisation_floor(c, t).sigma_floor_mps, 0.0824, 1e-4);
  c.floor_from_bin = false;
  EXPECT_DOUBLE_EQ(with_quantisation_floor(c, t).sigma_floor_mps, c.sigma_floor_mps);
  // dataset_config takes dataset.yaml's bin; a user's config still wins.
  Dataset ds;
  EXPECT_EQ(dataset_config(ds).doppler.ego.bin_mps, 0.0);  // learnt as the scans come
  ds.info.radar.radial_velocity_resolution_mps = 0.2853;
  EXPECT_DOUBLE_EQ(dataset_config(ds).doppler.ego.bin_mps, 0.2853);
  EXPECT_DOUBLE_EQ(
      read_pipeline_config_text("doppler: {bin_mps: 0.1}\n", "u.yaml", dataset_config(ds)).doppler.ego.bin_mps, 0.1);
}

TEST(Calibration, ReadsWhatMrioCalibrateWritesAndNamesBadKeys) {
  const std::string dir = std::string(MRIO_BINARY_DIR) + "/test_calibration_yaml";
  std::filesystem::create_directories(dir);
  // The form tools/mrio/cmd_calibrate.cpp writes.
  std::ofstream(dir + "/good.yaml") << "# mrio calibrate x: doppler\n"
                                       "T_body_radar: {translation: [0.15, 0, 0.2], rotation_xyzw: [0, 0, 0.7071068, 0.7071068]}\n"
                                       "radar_time_offset_s: 0.0184  # radar stamp minus IMU time\n";
  const Calibration c = read_calibration(dir + "/good.yaml");
  EXPECT_NEAR(c.radar_time_offset_s, 0.0184, 1e-12);
  EXPECT_LT((c.T_body_radar.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-6);
  const PipelineConfig p = apply_calibration(c, PipelineConfig{});
  EXPECT_NEAR(p.state.initial_time_offset_s, 0.0184, 1e-12);
  EXPECT_EQ(p.rig.T_body_radar.translation(), Eigen::Vector3d(0.15, 0, 0.2));
  std::ofstream(dir + "/bad.yaml") << "radar_time_offset_s: 5\nextra: 1\n";
  try {
    read_calibration(dir + "/bad.yaml");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.yaml:1: 'T_body_radar': missing required key"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:1: 'radar_time_offset_s': must be within -1..1 s"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:2: 'extra': unknown key"), std::string::npos) << m;
  }
}

TEST(Pipeline, UnknownVariantIsAClearError) {
  try {
    variant_config("lstm-magic");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("known: milli-rio, milli-rio-doppler, icp, cv, imu-only, no-association, doppler-imu"),
              std::string::npos);
  }
}

TEST(Pipeline, AblationsDifferFromMilliRioInOneThing) {
  const PipelineConfig main = variant_config("milli-rio");
  EXPECT_EQ(main.motion_model, "lstm");  // the paper's learned model
  EXPECT_TRUE(main.gravity.enabled);
  EXPECT_EQ(variant_config("cv").motion_model, "constant-velocity");
  EXPECT_EQ(variant_config("icp").motion_model, "lstm");
  EXPECT_EQ(variant_config("icp").matcher.type, MatcherType::kIcp);
  EXPECT_FALSE(variant_config("no-association").registration.use_association);
  const PipelineConfig d = variant_config("doppler-imu");
  EXPECT_TRUE(d.doppler.enabled && d.state.accel_bias && !d.registration.enabled && !d.learned_velocity.enabled);
  EXPECT_EQ(d.motion_model, "imu-integration");
  EXPECT_TRUE(variant_config("milli-rio-doppler").doppler.enabled);
  EXPECT_EQ(variant_config("milli-rio-doppler").motion_model, "lstm");
  EXPECT_TRUE(main.standstill.enabled);
  EXPECT_FALSE(variant_config("imu-only").standstill.enabled);  // standstill is read from the radar
  // A configured motion model carries through every radar variant but cv.
  PipelineConfig base;
  base.motion_model = "constant-velocity";
  EXPECT_EQ(variant_config("icp", base).motion_model, "constant-velocity");
  EXPECT_EQ(variant_config("milli-rio", base).motion_model, "constant-velocity");
}

RadarScan still_scan(TimeNs t, int n, int moving) {
  // n points on a ring 3-6 m ahead, SNR 20 dB; the first `moving` of them show a Doppler of 0.3 m/s.
  RadarScan s;
  s.t = t;
  for (int i = 0; i < n; ++i) {
    RadarDetection d;
    const double a = -0.8 + 1.6 * i / std::max(n - 1, 1);
    const double r = 3.0 + (i % 4);
    d.p_radar = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.3 * ((i % 3) - 1));
    d.snr_db = 20.0;
    d.doppler_mps = i < moving ? 0.3 : 0.0;
    s.detections.push_back(d);
  }
  return s;
}

TEST(Standstill, ZeroDopplerOnNearlyEveryPointIsStandstill) {
  StandstillConfig c;
  EXPECT_TRUE(shows_standstill(still_scan(0, 20, 0), c));
  EXPECT_TRUE(shows_standstill(still_scan(0, 20, 2), c));   // 90%: CFAR false alarms are allowed
  EXPECT_FALSE(shows_standstill(still_scan(0, 20, 3), c));  // 85%
  EXPECT_FALSE(shows_standstill(still_scan(0, 7, 0), c));   // too few points to decide
  RadarScan weak = still_scan(0, 20, 0);
  for (auto& d : weak.detections) d.snr_db = 5.0;
  EXPECT_FALSE(shows_standstill(weak, c));  // only points above min_snr_db count
}

struct StillRun {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), b_g = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  std::vector<bool> standstill, turning;  // per scan
  double max_move_while_turning = 0.0;    // [m], from the position when the turn began
};

// A platform 10 s in front of a static scene (zero Doppler) with a 0.004 rad/s yaw-rate bias. From 2 s to
// `until` the gyro also reads `turn` rad/s of yaw rate and the accelerometer `accel` m/s^2 forward.
StillRun still_run(bool standstill, double turn = 0.0, double accel = 0.0, TimeNs until = 0,
                   bool turn_in_place = true, bool registration = true) {
  PipelineConfig c;
  c.standstill.enabled = standstill;
  c.standstill.turn_in_place = turn_in_place;
  c.registration.enabled = registration;
  // The standstill decision's own effect: the floor update would hold the vertical part of the drift at rest.
  c.floor.enabled = false;
  OdometryPipeline pipe(c);
  StillRun r;
  const TimeNs dt_imu = 5'000'000, dt_radar = 50'000'000;
  std::optional<Eigen::Vector3d> turn_start;  // the position at the turn's first scan
  const auto take = [&](const PoseEstimate& e) {
    r.standstill.push_back(e.standstill);
    r.turning.push_back(std::any_of(e.updates.begin(), e.updates.end(), [](const UpdaterResult& u) {
      return u.name == "turn_in_place" && u.accepted;
    }));
    if (e.t <= 2'000'000'000 || e.t > until) return;
    if (!turn_start) turn_start = e.T_world_body.translation();
    r.max_move_while_turning = std::max(r.max_move_while_turning, (e.T_world_body.translation() - *turn_start).norm());
  };
  for (int k = 0; k <= 200; ++k) {
    const TimeNs t = k * dt_radar;
    for (TimeNs ti = t - dt_radar + dt_imu; ti <= t; ti += dt_imu) {
      const bool on = ti > 2'000'000'000 && ti <= until;
      ImuSample s;
      s.t = std::max<TimeNs>(ti, 0);
      s.gyro = Eigen::Vector3d(0.0, 0.0, 0.004 + (on ? turn : 0.0));
      s.accel = Eigen::Vector3d(on ? accel : 0.0, 0.0, 9.81);
      pipe.feed_imu(s);
    }
    for (const auto& e : pipe.feed_radar(still_scan(t + 1, 24, 0))) take(e);
  }
  for (const auto& e : pipe.flush()) take(e);
  r.p = pipe.filter().state().p_world;
  r.b_g = pipe.filter().state().b_g;
  const Eigen::Vector3d x = pipe.filter().state().q_world_body * Eigen::Vector3d::UnitX();
  r.yaw = std::atan2(x.y(), x.x());
  return r;
}

int count(const std::vector<bool>& v, std::size_t from, std::size_t to) {
  return static_cast<int>(std::count(v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(to), true));
}

TEST(Standstill, HoldsThePoseAndFindsTheYawRateBias) {
  const StillRun on = still_run(true), off = still_run(false);
  ASSERT_EQ(on.standstill.size(), 201u);
  EXPECT_GT(count(on.standstill, 0, 201), 190);
  EXPECT_EQ(count(off.standstill, 0, 201), 0);
  EXPECT_NEAR(on.b_g.z(), 0.004, 0.001);  // the yaw-rate bias is observed
  EXPECT_LT(std::abs(on.yaw), 0.5 * std::abs(off.yaw));
  EXPECT_LT(on.p.norm(), 0.02);  // the learned model's drift at rest is held off
  // Without it the network's drift at rest is 4.4 cm (float inference; 5.2 cm evaluated in double, a
  // chaotic difference: the filter feeds its velocity back into the network), against 1.0 cm with it.
  EXPECT_GT(off.p.norm(), 3.0 * on.p.norm());
}

TEST(Standstill, TurningInPlaceOrAcceleratingIsNotStandstill) {
  // Zero Doppler throughout, but the IMU disagrees: turning in place for 2 s (scans 41-80; the radar's
  // lever arm is short), or starting off at 0.5 m/s^2 for 0.3 s (scans 41-46; under half a Doppler bin).
  const StillRun turn = still_run(true, 0.3, 0.0, 4'000'000'000);
  ASSERT_EQ(turn.standstill.size(), 201u);
  EXPECT_GT(count(turn.standstill, 0, 40), 35);
  EXPECT_EQ(count(turn.standstill, 41, 81), 0);
  const StillRun start = still_run(true, 0.0, 0.5, 2'300'000'000);
  ASSERT_EQ(start.standstill.size(), 201u);
  EXPECT_EQ(count(start.standstill, 41, 47), 0);
  EXPECT_EQ(count(start.turning, 41, 47), 0);  // accelerating is no turn in place either
}

TEST(Standstill, TurningInPlaceHoldsThePosition) {
  // The same turn in place: zero Doppler, no horizontal acceleration, the gyro at 0.3 rad/s for 2 s. The
  // synthetic scan does not turn with the platform, so registration is left out: the hold is the filter's.
  const StillRun on = still_run(true, 0.3, 0.0, 4'000'000'000, true, false);
  const StillRun off = still_run(true, 0.3, 0.0, 4'000'000'000, false, false);
  // THEN it is told from standstill and from motion, and the position holds through it
  EXPECT_GT(count(on.turning, 41, 81), 35);
  EXPECT_EQ(count(on.turning, 0, 40), 0);
  EXPECT_EQ(count(off.turning, 0, 201), 0);
  std::printf("largest move while turning in place: %.4f m detected, %.4f m not\n", on.max_move_while_turning,
              off.max_move_while_turning);
  EXPECT_LT(on.max_move_while_turning, 0.005);
  EXPECT_LT(on.max_move_while_turning, 0.5 * off.max_move_while_turning);
}

}  // namespace
}  // namespace mrio
