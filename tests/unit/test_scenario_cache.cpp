// tests/support/scenario_cache: the shipped scenarios' simulations that the regression suite and the realism
// tests share, kept in the build folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "estimator/dataset.hpp"
#include "tests/support/scenario_cache.hpp"

namespace mrio::test {
namespace {

namespace fs = std::filesystem;
const std::string kDefault = std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml";

std::string bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A folder of its own under the temp dir, removed at the end of the test.
struct TempDir {
  fs::path path = fs::temp_directory_path() / ("mrio_scenario_cache_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

/// Every file of a dataset folder, byte for byte.
void expect_same_dataset(const fs::path& a, const fs::path& b) {
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    ++files;
    EXPECT_EQ(bytes(e.path()), bytes(b / e.path().filename())) << e.path().filename();
  }
  EXPECT_GE(files, 4u);
}

TEST(ScenarioCache, ACachedSimulationIsTheFreshOneAndItsKeyFollowsTheSimulatorsBuild) {
  // GIVEN the default scenario from the cache (simulated now, or by an earlier test of this build)
  const sim::SimulationResult cached = cached_simulation(kDefault);
  // WHEN it is simulated afresh as the tests did before the cache
  const sim::SimulationResult fresh = sim::simulate(sim::load_scenario(kDefault), 2);
  // THEN the dataset and every frame's truth are the same bytes
  const TempDir t;
  write_dataset((t.path / "cached").string(), cached.dataset);
  write_dataset((t.path / "fresh").string(), fresh.dataset);
  expect_same_dataset(t.path / "cached", t.path / "fresh");
  ASSERT_EQ(cached.frames.size(), fresh.frames.size());
  write_frames((t.path / "cached.bin").string(), "k", cached);
  write_frames((t.path / "fresh.bin").string(), "k", fresh);
  EXPECT_EQ(bytes(t.path / "cached.bin"), bytes(t.path / "fresh.bin"));
  // AND a second read is the same again
  write_frames((t.path / "again.bin").string(), "k", cached_simulation(kDefault));
  EXPECT_EQ(bytes(t.path / "again.bin"), bytes(t.path / "fresh.bin"));
  // AND the key names the simulator's libraries instead of this program, so every test executable shares it
  const std::string key = cache_key(kDefault);
  EXPECT_EQ(key.find("\nprogram "), std::string::npos) << key;
  EXPECT_NE(key.find("\nsimulator "), std::string::npos) << key;
  EXPECT_NE(key.find("\nseed 7\n"), std::string::npos) << key;
}

TEST(ScenarioCache, FramesReadBackBitForBitAndAnotherKeyOrADamagedFileIsAMiss) {
  // GIVEN two seconds of the default scenario, its frames written under a key
  sim::Scenario s = sim::load_scenario(kDefault);
  s.duration_s = 2.0;
  const sim::SimulationResult run = sim::simulate(s, 2);
  const TempDir t;
  const std::string path = (t.path / "frames.bin").string();
  write_frames(path, "key one\n", run);
  // WHEN they are read back under the same key, beside the dataset's scans
  // THEN every frame, detection, truth and true position is the same
  sim::SimulationResult back;
  back.dataset.radar = run.dataset.radar;
  ASSERT_TRUE(read_frames(path, "key one\n", back));
  ASSERT_EQ(back.frames.size(), run.frames.size());
  std::size_t detections = 0;
  for (std::size_t k = 0; k < back.frames.size(); ++k) {
    const sim::RadarFrame &a = run.frames[k], &b = back.frames[k];
    EXPECT_EQ(a.scan.t, b.scan.t);
    EXPECT_EQ(a.scan.frame, b.scan.frame);
    EXPECT_EQ(a.rays, b.rays);
    EXPECT_EQ(a.secondary_rays, b.secondary_rays);
    ASSERT_EQ(a.scan.detections.size(), b.scan.detections.size());
    for (std::size_t i = 0; i < a.scan.detections.size(); ++i, ++detections) {
      const RadarDetection &x = a.scan.detections[i], &y = b.scan.detections[i];
      EXPECT_EQ(x.p_radar, y.p_radar);
      EXPECT_EQ(x.doppler_mps, y.doppler_mps);
      EXPECT_EQ(x.snr_db, y.snr_db);
      EXPECT_EQ(x.noise_db, y.noise_db);
      EXPECT_EQ(x.truth, y.truth);
      EXPECT_EQ(a.p_true_radar[i], b.p_true_radar[i]);
      EXPECT_EQ(a.range_true_m[i], b.range_true_m[i]);
    }
  }
  EXPECT_GT(detections, 500u);
  // AND another key, a truncated file, a longer file or no file is a miss
  sim::SimulationResult miss;
  miss.dataset.radar = run.dataset.radar;
  EXPECT_FALSE(read_frames(path, "key two\n", miss));
  const auto size = fs::file_size(path);
  fs::copy_file(path, t.path / "long.bin");
  std::ofstream(t.path / "long.bin", std::ios::app) << 'x';
  EXPECT_FALSE(read_frames((t.path / "long.bin").string(), "key one\n", miss));
  fs::resize_file(path, size - 3);
  EXPECT_FALSE(read_frames(path, "key one\n", miss));
  EXPECT_FALSE(read_frames((t.path / "none.bin").string(), "key one\n", miss));
}

}  // namespace
}  // namespace mrio::test
