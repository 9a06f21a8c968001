// Scenario regression suite: every shipped scenario, simulated with its seed, run through the main variant
// (milli-rio), must stay within the accuracy thresholds it carries. Release builds only (label: scenario).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "estimator/runner.hpp"
#include "sim/scenario.hpp"
#include "tests/support/scenario_cache.hpp"

namespace mrio {
namespace {

namespace fs = std::filesystem;
const std::string kScenarios = std::string(MRIO_SOURCE_DIR) + "/scenarios/";

std::vector<std::string> scenarios_with_thresholds() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    if (e.path().extension() != ".yaml") continue;
    if (sim::load_scenario(e.path().string()).thresholds.present) out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class Regression : public ::testing::TestWithParam<std::string> {};

TEST_P(Regression, MainVariantStaysWithinItsThresholds) {
  const sim::Scenario s = sim::load_scenario(kScenarios + GetParam() + ".yaml");
  // simulate(s, 2), kept in the build folder for this build of the simulator (test_radar_sim reads it too)
  const Dataset ds = test::cached_simulation(kScenarios + GetParam() + ".yaml").dataset;
  EvalConfig eval;
  eval.alignment = Alignment::kOrigin;
  const RunResult r = run_dataset(ds, config_for(ds, "milli-rio"), eval);
  ASSERT_TRUE(r.evaluated);
  std::printf("%s: ATE %.2f cm RMSE, %.2f deg RMSE, drift %.2f%%, association precision %.3f recall %.3f\n",
              GetParam().c_str(), 100 * r.eval.ate_trans_m.rmse, r.eval.ate_rot_deg.rmse, r.drift_pct,
              r.association.precision, r.association.recall);
  EXPECT_LE(r.eval.ate_trans_m.rmse, s.thresholds.max_ate_trans_rmse_m);
  EXPECT_LE(r.eval.ate_rot_deg.rmse, s.thresholds.max_ate_rot_rmse_deg);
  EXPECT_GE(r.association.precision, s.thresholds.min_association_precision);
  EXPECT_EQ(r.poses.size(), ds.radar.size());  // every scan produced a (finite) pose
}

INSTANTIATE_TEST_SUITE_P(Scenarios, Regression, ::testing::ValuesIn(scenarios_with_thresholds()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace mrio
