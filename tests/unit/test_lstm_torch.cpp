// The Eigen forward pass equals libtorch's on the same weights and inputs (built where libtorch is).
#include <gtest/gtest.h>

#include <random>

#include "estimator/lstm_motion.hpp"
#include "tools/motion_train/trainer.hpp"

namespace mrio::motion_train {
namespace {

TEST(LstmTorch, EigenForwardEqualsLibtorchWithin1e5) {
  // GIVEN a briefly trained network (real weights, batch-norm statistics and normalisation) ...
  const sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/training/val_1.yaml");
  SampleConfig sc;
  sc.stride_s = 0.2;
  const Samples data = make_samples(s, sc);
  TrainConfig tc;
  tc.hidden = 32;
  tc.epochs = 2;
  tc.threads = 1;
  const TrainResult r = train(data, data, sc, tc);
  // WHEN both implementations run it on the same inputs
  const std::vector<float> torch_out = torch_forward(r.net, data);
  // THEN they agree within 1e-5 on the network's (normalised) outputs
  double worst = 0.0;
  for (std::size_t i = 0; i < data.n; ++i) {
    const Eigen::VectorXd y =
        (r.net.predict(data.window_of(i), data.extra_of(i)) - r.net.out_mean).cwiseQuotient(r.net.out_std);
    for (int j = 0; j < 6; ++j) worst = std::max(worst, std::abs(y[j] - torch_out[i * 6 + j]));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(data.n, 500u);
  std::printf("worst |eigen - libtorch| over %zu samples x 6 outputs: %.2e\n", data.n, worst);
}

}  // namespace
}  // namespace mrio::motion_train
