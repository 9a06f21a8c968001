#pragma once
/// Training of the learned motion model with libtorch (CPU), and the export of its weights to the file the
/// estimator's Eigen inference reads. The only files of the project that include libtorch.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "estimator/lstm_motion.hpp"
#include "tools/motion_train/samples.hpp"

namespace mrio::motion_train {

struct TrainConfig {
  int hidden = 256;  ///< the paper's size
  double dropout = 0.25;
  int epochs = 30;
  int patience = 4;  ///< epochs without a better validation loss before stopping
  int batch = 256;
  double learning_rate = 1e-3;
  std::uint64_t seed = 1;
  int threads = 2;
  double max_minutes = 25.0;  ///< stop after this long (the model with the best validation loss is kept)
};

struct EpochReport {
  int epoch = 0;
  double train_loss = 0, val_loss = 0, seconds = 0, eta_s = 0;
  bool best = false;
};

struct TrainResult {
  LstmMotionNet net;  ///< the best epoch's weights
  std::vector<EpochReport> epochs;
  double best_val_loss = 0;
  std::string stop_reason;
};

/// Trains on `train`, early-stopping on `val` (normalisation from the training set); `progress` is called
/// after each epoch. Deterministic for a seed on one thread count.
TrainResult train(const Samples& train, const Samples& val, const SampleConfig& samples, const TrainConfig& config,
                  const std::function<void(const EpochReport&)>& progress = {});

/// The libtorch network's output (normalised units) on the samples, for the equality test against Eigen.
/// `net` is exported into a fresh libtorch module, which must reproduce it exactly.
std::vector<float> torch_forward(const LstmMotionNet& net, const Samples& samples);

}  // namespace mrio::motion_train
