// The noise-only detection value's statistics against their definition, drawn the way the chip forms it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/cfar_noise.hpp"
#include "sim/rng.hpp"

namespace mrio::sim {
namespace {

// D = antenna mean of 10 log10 |x|^2, x unit complex Gaussian: drawn from its definition, not from E.
std::vector<double> draw_detection_values(int antennas, int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> d(static_cast<std::size_t>(count));
  for (double& v : d) {
    double sum = 0.0;
    for (int a = 0; a < antennas; ++a) {
      const double re = rng.normal(std::sqrt(0.5)), im = rng.normal(std::sqrt(0.5));
      sum += 10.0 * std::log10(re * re + im * im);
    }
    v = sum / antennas;
  }
  return d;
}

TEST(CfarNoise, DigammaAndTrigammaMatchTheirKnownValues) {
  EXPECT_NEAR(digamma(1.0), -0.5772156649015329, 1e-12);
  EXPECT_NEAR(digamma(0.5), -0.5772156649015329 - 2.0 * std::log(2.0), 1e-12);
  EXPECT_NEAR(digamma(10.0) - digamma(9.0), 1.0 / 9.0, 1e-12);  // psi(x + 1) = psi(x) + 1/x
  EXPECT_NEAR(trigamma(1.0), M_PI * M_PI / 6.0, 1e-12);
  EXPECT_NEAR(trigamma(0.5), M_PI * M_PI / 2.0, 1e-11);
  EXPECT_NEAR(trigamma(0.01), 1.0 / (0.01 * 0.01) + M_PI * M_PI / 6.0, 0.05);  // pole at 0
}

TEST(CfarNoise, MeanSpreadAndTailMatchDrawsOfTheDetectionValue) {
  // GIVEN a million noise-only 12-antenna cells formed as the chip forms them
  const NoiseDetectionValue model(12);
  std::vector<double> d = draw_detection_values(12, 1000000, 7);
  double mean = 0.0, sq = 0.0;
  for (double v : d) mean += v, sq += v * v;
  mean /= d.size();
  const double sd = std::sqrt(sq / d.size() - mean * mean);
  // THEN mean and spread are the closed forms
  EXPECT_NEAR(mean, NoiseDetectionValue::mean_db(), 0.005);
  EXPECT_NEAR(sd, model.sd_db(), 0.005);
  // AND the saddle-point tail is within 10% of the drawn share from the median to the 1e-4 tail
  std::sort(d.begin(), d.end());
  for (double share : {0.5, 0.1, 1e-2, 1e-3, 1e-4}) {
    const double t = d[static_cast<std::size_t>((1.0 - share) * d.size())];
    EXPECT_NEAR(model.exceedance(t), share, 0.1 * share + 2.0 / std::sqrt(d.size() / share) * share) << "at " << t << " dB";
  }
  // AND it is far lighter than a Gaussian's (log of an exponential has a short upper tail): 6 sd out
  const double t6 = NoiseDetectionValue::mean_db() + 6.0 * model.sd_db();
  EXPECT_LT(model.exceedance(t6), 0.1 * 0.5 * std::erfc(6.0 / std::sqrt(2.0)));
  EXPECT_GT(model.exceedance(t6), 0.0);
  // AND it falls monotonically into the 15 dB tail a shipped threshold reaches
  double last = 1.0;
  for (double t = -4.0; t <= 15.0; t += 0.5) {
    const double p = model.exceedance(t);
    EXPECT_LE(p, last) << t;
    last = p;
  }
  EXPECT_LT(model.exceedance(-2.5 + 15.0), 1e-12);
}

TEST(CfarNoise, DrawsAboveAThresholdFollowTheConditionalTail) {
  // GIVEN drawn cells above a threshold with a 1% tail, and the model's conditional quantiles
  const NoiseDetectionValue model(12);
  std::vector<double> d = draw_detection_values(12, 400000, 11);
  std::sort(d.begin(), d.end());
  const double t0 = d[static_cast<std::size_t>(0.99 * d.size())];
  const std::vector<double> above(d.begin() + static_cast<long>(0.99 * d.size()), d.end());
  // THEN the conditional median and 90% point agree with the drawn ones within a tenth of a dB
  EXPECT_DOUBLE_EQ(model.quantile_above(t0, 0.0), t0);
  EXPECT_NEAR(model.quantile_above(t0, 0.5), above[above.size() / 2], 0.1);
  EXPECT_NEAR(model.quantile_above(t0, 0.9), above[above.size() * 9 / 10], 0.1);
  EXPECT_GT(model.quantile_above(t0, 0.99), model.quantile_above(t0, 0.9));
  // AND the tabled sampler the simulator uses gives the same quantiles
  const NoiseTailSampler sampler(model, t0);
  EXPECT_NEAR(sampler.probability(), 0.01, 0.001);
  for (double u : {0.0, 0.1, 0.5, 0.9, 0.999, 0.999999})
    EXPECT_NEAR(sampler.draw(u), model.quantile_above(t0, u), 0.01) << "u = " << u;
}

}  // namespace
}  // namespace mrio::sim
