// The sweeps' dataset cache: keyed by every input file's bytes, the seed and the program; an entry reads
// back as exactly the simulated dataset; a damaged, foreign or unwritable cache is a miss, not an error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "estimator/runner.hpp"
#include "sim/scenario.hpp"
#include "tools/sweep/dataset_cache.hpp"

namespace mrio::sweep {
namespace {

namespace fs = std::filesystem;

/// A copy of the office scenario with its scene, meshes and .cfg in a fresh folder (so they can be edited).
std::string copied_scenario(const std::string& name) {
  const fs::path d = fs::path(MRIO_BINARY_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d / "scenes");
  const fs::path src(MRIO_SOURCE_DIR);
  fs::copy(src / "scenes/cluttered_office.yaml", d / "scenes/cluttered_office.yaml");
  fs::copy(src / "scenes/meshes", d / "scenes/meshes", fs::copy_options::recursive);
  const sim::Scenario s = sim::load_scenario((src / "scenarios/t6_office_mixed.yaml").string());
  fs::copy(s.radar_config_file, d / "radar.cfg");
  std::string text;
  {
    std::ifstream in((src / "scenarios/t6_office_mixed.yaml").string());
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto replace_value = [&](const std::string& key, const std::string& value) {
    const auto at = text.find("\n" + key + ":");
    ASSERT_NE(at, std::string::npos) << key;
    const auto end = text.find('\n', at + 1);
    text.replace(at + 1, end - at - 1, key + ": " + value);
  };
  replace_value("scene", "scenes/cluttered_office.yaml");
  replace_value("radar_config", "radar.cfg");
  std::ofstream((d / "scenario.yaml").string()) << text << "duration: 2.0\n";
  return (d / "scenario.yaml").string();
}

TEST(DatasetCache, TheKeyChangesWithEveryInputFileAndTheSeed) {
  const std::string scenario = copied_scenario("cache_key");
  const fs::path d = fs::path(scenario).parent_path();
  const std::string k = DatasetCache::key(scenario, 3);
  EXPECT_EQ(DatasetCache::key(scenario, 3), k);  // deterministic
  EXPECT_NE(DatasetCache::key(scenario, 4), k);
  EXPECT_NE(k.find("program build-id "), std::string::npos) << k;
  auto touched = [&](const fs::path& f) {
    const std::string before = DatasetCache::key(scenario, 3);
    std::ofstream(f.string(), std::ios::app) << "\n# edited\n";
    return DatasetCache::key(scenario, 3) != before;
  };
  EXPECT_TRUE(touched(d / "scenes/meshes/trolley.obj")) << "a mesh the scene names";
  EXPECT_TRUE(touched(d / "scenes/cluttered_office.yaml"));
  EXPECT_TRUE(touched(d / "radar.cfg"));
  EXPECT_TRUE(touched(scenario));
}

TEST(DatasetCache, AStoredDatasetReadsBackExactlyAndRunsTheSame) {
  const std::string scenario = copied_scenario("cache_roundtrip");
  const fs::path dir = fs::path(MRIO_BINARY_DIR) / "cache_roundtrip_store";
  fs::remove_all(dir);
  const DatasetCache cache(dir.string());
  const std::string key = DatasetCache::key(scenario, 5);
  EXPECT_FALSE(cache.load(key));
  const Dataset sim = sim::simulate(sim::load_scenario(scenario), 1, 5).dataset;
  cache.store(key, sim);
  const auto back = cache.load(key);
  ASSERT_TRUE(back);
  ASSERT_EQ(back->imu.size(), sim.imu.size());
  for (std::size_t i = 0; i < sim.imu.size(); ++i) {
    ASSERT_EQ(back->imu[i].t, sim.imu[i].t);
    ASSERT_EQ(back->imu[i].gyro, sim.imu[i].gyro);
    ASSERT_EQ(back->imu[i].accel, sim.imu[i].accel);
  }
  ASSERT_EQ(back->radar.size(), sim.radar.size());
  for (std::size_t i = 0; i < sim.radar.size(); ++i) {
    ASSERT_EQ(back->radar[i].t, sim.radar[i].t);
    ASSERT_EQ(back->radar[i].frame, sim.radar[i].frame);
    ASSERT_EQ(back->radar[i].detections.size(), sim.radar[i].detections.size());
    for (std::size_t j = 0; j < sim.radar[i].detections.size(); ++j) {
      const auto &a = back->radar[i].detections[j], &b = sim.radar[i].detections[j];
      ASSERT_EQ(a.p_radar, b.p_radar);
      ASSERT_EQ(a.doppler_mps, b.doppler_mps);
      ASSERT_EQ(a.snr_db, b.snr_db);
      ASSERT_EQ(a.noise_db, b.noise_db);
      ASSERT_EQ(a.truth, b.truth);
    }
  }
  // The estimator cannot tell them apart: every pose is bit for bit the same.
  const RunResult a = run_dataset(sim, config_for(sim, "milli-rio"), {});
  const RunResult b = run_dataset(*back, config_for(*back, "milli-rio"), {});
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i)
    ASSERT_EQ(a.poses[i].T_world_body.matrix(), b.poses[i].T_world_body.matrix());
  // A second store leaves the entry alone.
  cache.store(key, sim);
  EXPECT_TRUE(cache.load(key));
}

TEST(DatasetCache, ADamagedForeignOrUnwritableCacheIsAMissNotAnError) {
  const std::string scenario = copied_scenario("cache_damage");
  const fs::path dir = fs::path(MRIO_BINARY_DIR) / "cache_damage_store";
  fs::remove_all(dir);
  const DatasetCache cache(dir.string());
  const std::string key = DatasetCache::key(scenario, 1);
  cache.store(key, sim::simulate(sim::load_scenario(scenario), 1, 1).dataset);
  ASSERT_TRUE(cache.load(key));
  // another key under the same hash (a collision) is not this dataset
  EXPECT_FALSE(cache.load(key + "x"));  // hashes elsewhere: no entry
  {
    std::ofstream((fs::path(cache.entry(key)) / "key.txt").string(), std::ios::trunc) << "another key";
  }
  EXPECT_FALSE(cache.load(key));
  { std::ofstream((fs::path(cache.entry(key)) / "key.txt").string(), std::ios::trunc) << key; }
  // a truncated file is a miss with a warning
  fs::resize_file(fs::path(cache.entry(key)) / "imu.csv", 100);
  testing::internal::CaptureStderr();
  EXPECT_FALSE(cache.load(key));
  EXPECT_NE(testing::internal::GetCapturedStderr().find("does not read"), std::string::npos);
  // a cache that cannot be written is a warning; the sweep goes on
  const fs::path file = fs::path(MRIO_BINARY_DIR) / "cache_is_a_file";
  std::ofstream(file.string()) << "x";
  const DatasetCache bad((file / "sub").string());
  testing::internal::CaptureStderr();
  EXPECT_NO_THROW(bad.store(key, sim::simulate(sim::load_scenario(scenario), 1, 1).dataset));
  EXPECT_NE(testing::internal::GetCapturedStderr().find("going on without it"), std::string::npos);
}

}  // namespace
}  // namespace mrio::sweep
