// Sweep specs and their settings: grid products, Latin hypercube strata, determinism, config paths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "estimator/error.hpp"
#include "tools/sweep/sweep.hpp"

namespace mrio::sweep {
namespace {

std::string write_spec(const std::string& name, const std::string& body) {
  const std::string path = std::string(MRIO_BINARY_DIR) + "/" + name;
  std::ofstream(path) << "scenarios: [" << MRIO_SOURCE_DIR << "/scenarios/default_fast.yaml]\nseeds: [1, 2]\n" << body;
  return path;
}

TEST(Sweep, GridIsTheProductOfValuesAfterTheDefault) {
  const Spec s = read_spec(write_spec("grid.yaml",
                                      "parameters:\n  association.d_tau: {min: 0.2, max: 0.8, steps: 4}\n"
                                      "  association.forward_only: [true, false]\n"));
  const auto sets = settings(s);
  ASSERT_EQ(sets.size(), 1u + 4u * 2u);
  EXPECT_TRUE(sets[0].empty());
  EXPECT_EQ(sets[1], (Setting{{"association.d_tau", "0.2"}, {"association.forward_only", "true"}}));
  EXPECT_EQ(sets[8], (Setting{{"association.d_tau", "0.8"}, {"association.forward_only", "false"}}));
  EXPECT_EQ(cells(s, sets.size()).size(), 9u * 2u);
  // A setting changes exactly the named parameters
  const PipelineConfig c = apply_setting(PipelineConfig{}, sets[8]);
  EXPECT_EQ(c.association.d_tau, 0.8);
  EXPECT_FALSE(c.association.forward_only);
  EXPECT_EQ(c.association.max_value_m2, PipelineConfig{}.association.max_value_m2);
}

TEST(Sweep, LatinHypercubePutsOneDrawInEveryStratumAndIsSeeded) {
  const std::string body =
      "sampling: lhs\nsamples: 20\nsampler_seed: 5\nparameters:\n"
      "  association.d_tau: {min: 0.0, max: 1.0}\n  association.max_value_m2: {min: 0.0, max: 2.0}\n";
  const Spec s = read_spec(write_spec("lhs.yaml", body));
  const auto a = settings(s), b = settings(s);
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), 21u);
  for (std::size_t k = 0; k < 2; ++k) {
    std::set<int> strata;
    const double scale = k == 0 ? 1.0 : 2.0;
    for (std::size_t i = 1; i < a.size(); ++i) strata.insert(static_cast<int>(std::stod(a[i][k].second) / scale * 20));
    EXPECT_EQ(strata.size(), 20u) << "parameter " << k;
  }
  Spec other = s;
  other.sampler_seed = 6;
  EXPECT_NE(settings(other), a);
  // Random sampling draws in range, not stratified
  other.sampling = Sampling::kRandom;
  for (const auto& st : settings(other)) {
    for (const auto& [p, v] : st) {
      EXPECT_GE(std::stod(v), 0.0);
      EXPECT_LE(std::stod(v), 2.0);
    }
  }
}

TEST(Sweep, BadSpecsAreNamedWithFileAndKey) {
  EXPECT_THROW(read_spec(write_spec("bad1.yaml", "parameters:\n  association.nope: [1]\n")), Error);
  try {
    read_spec(write_spec("bad2.yaml", "sampling: sobol\nparameters:\n  association.d_tau: [1]\n"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad2.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'sobol' is not one of grid, random, lhs"), std::string::npos) << e.what();
  }
  try {
    read_spec(write_spec("bad3.yaml", "parameters:\n  association.d_tau: {min: 1, max: 0, steps: 2}\n"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max is below min"), std::string::npos) << e.what();
  }
  // Found by fuzzing: a list where a scenario name or a parameter path belongs escaped as yaml-cpp's
  // "bad conversion" without the file name.
  try {
    const std::string path = std::string(MRIO_BINARY_DIR) + "/bad4.yaml";
    std::ofstream(path) << "scenarios: [{a: b}]\nparameters:\n  ? [association.d_tau]\n  : [1]\n";
    read_spec(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad4.yaml:1: 'scenarios': expected a scenario file name"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("bad4.yaml:3: 'parameters': a key must be a plain name"), std::string::npos)
        << e.what();
  }
}

TEST(Sweep, ATornOrForeignCellsFileIsAnErrorNotACrash) {
  // A header with fewer columns than a cells file has (a torn write of the first lines) once indexed a row
  // out of bounds on resume.
  const std::string path = std::string(MRIO_BINARY_DIR) + "/torn_cells.csv";
  std::ofstream(path) << "# mrio sweep fingerprint=0123\ncell_id,setting\n0,0\n";
  try {
    read_cells(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("torn_cells.csv:2: header has 2 columns"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mrio::sweep
