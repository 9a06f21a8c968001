#pragma once
/// The learned motion model's velocity on the body axes it predicts from the IMU alone (lateral and vertical
/// for the shipped model): without it nothing observes those components, the filter's velocity wanders by
/// the accelerometer's bias (1 m/s vertical after 25 s), and through the gravity update's centripetal term
/// it tilts the attitude.

#include "estimator/updaters/updater.hpp"

namespace mrio {

struct LearnedVelocityConfig {
  bool enabled = true;
  double sigma_mps = 0.03;  ///< [m/s]
};

class LearnedVelocityUpdater : public Updater {
 public:
  /// `model`: the propagator's motion model, asked after each prediction for its velocity observation.
  LearnedVelocityUpdater(const LearnedVelocityConfig& config, const MotionModel& model)
      : config_(config), model_(model) {}
  std::string_view name() const override { return "learned_velocity"; }
  UpdaterResult update(Ukf& ukf, const ScanContext& ctx) override;

 private:
  LearnedVelocityConfig config_;
  const MotionModel& model_;
};

}  // namespace mrio
