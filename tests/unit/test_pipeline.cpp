// The pipeline under bad input: reported and survived, never a crash or a NaN pose.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "estimator/error.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/runner.hpp"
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

TEST(PipelineConfigYaml, WrittenConfigReadsBackAndBadKeysAreNamed) {
  PipelineConfig c = variant_config("icp");
  c.use_doppler = true;
  c.association.d_tau = 0.55;
  c.noise.acceleration_density = 0.35;
  c.noise.imu_velocity_density = 0.22;
  c.imu_velocity = false;
  c.matcher.ndt_min_points_per_cell = 5;
  const std::string dir = std::string(MRIO_BINARY_DIR) + "/test_pipeline_config";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/c.yaml");
    f << pipeline_config_yaml(c);
  }
  const PipelineConfig back = read_pipeline_config(dir + "/c.yaml");
  EXPECT_EQ(pipeline_config_yaml(back), pipeline_config_yaml(c));
  EXPECT_EQ(back.matcher.type, MatcherType::kIcp);
  EXPECT_TRUE(back.use_doppler);
  EXPECT_FALSE(back.imu_velocity);
  EXPECT_EQ(back.matcher.ndt_min_points_per_cell, 5);
  EXPECT_DOUBLE_EQ(back.noise.imu_velocity_density, 0.22);
  std::ofstream(dir + "/bad.yaml") << "association:\n  d_tua: 0.5\nmatcher: {type: kd, ndt_min_points_per_cell: 2}\n"
                                      "noise:\n  imu_velocity_density: -0.1\n";
  try {
    read_pipeline_config(dir + "/bad.yaml");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.yaml:2: 'association.d_tua': unknown key"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:3: 'matcher.type': 'kd' is not ndt or icp"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:3: 'matcher.ndt_min_points_per_cell': must be >= 3"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml:5: 'noise.imu_velocity_density': must be >= 0"), std::string::npos) << m;
  }
}

TEST(Pipeline, UnknownVariantIsAClearError) {
  try {
    variant_config("lstm-magic");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("known: milli-rio, milli-rio-doppler, icp, cv, imu-only, no-association"),
              std::string::npos);
  }
}

TEST(Pipeline, AblationsDifferFromMilliRioInOneThing) {
  const PipelineConfig main = variant_config("milli-rio");
  EXPECT_EQ(main.motion_model, "lstm");  // the paper's learned model
  EXPECT_TRUE(main.use_gravity);
  EXPECT_EQ(variant_config("cv").motion_model, "constant-velocity");
  EXPECT_EQ(variant_config("icp").motion_model, "lstm");
  EXPECT_EQ(variant_config("icp").matcher.type, MatcherType::kIcp);
  EXPECT_FALSE(variant_config("no-association").use_association);
  EXPECT_TRUE(variant_config("milli-rio-doppler").use_doppler);
  EXPECT_EQ(variant_config("milli-rio-doppler").motion_model, "lstm");
  // A configured motion model carries through every radar variant but cv.
  PipelineConfig base;
  base.motion_model = "constant-velocity";
  EXPECT_EQ(variant_config("icp", base).motion_model, "constant-velocity");
  EXPECT_EQ(variant_config("milli-rio", base).motion_model, "constant-velocity");
}

}  // namespace
}  // namespace mrio
