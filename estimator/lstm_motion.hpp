#pragma once
/// The learned motion model (the paper's third contribution): a bidirectional LSTM over a window of
/// body-frame IMU samples, whose final states (batch-normalised) and the filter's body-frame velocity feed
/// a linear head that predicts the body-frame pose increment over the next radar interval. Inference runs
/// here with Eigen; training (libtorch) lives in tools/motion_train. File format: docs/motion-model-format.md.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimator/motion_model.hpp"

namespace mrio {

/// One direction of an LSTM layer in PyTorch's layout: gates stacked i, f, g, o.
struct LstmDirection {
  Eigen::MatrixXd w_ih;  ///< 4H x input
  Eigen::MatrixXd w_hh;  ///< 4H x H
  Eigen::VectorXd b;     ///< 4H (b_ih + b_hh)
};

/// The network and its normalisation.
struct LstmMotionNet {
  int input_dim = 6;               ///< gyro x y z [rad/s], accel x y z [m/s^2] per sample, body frame
  int hidden = 256;                ///< units per direction
  int window = 20;                 ///< IMU samples per prediction (ending at the interval's end)
  int extra_dim = 3;               ///< the filter's body-frame velocity at the interval's start [m/s]
  int output_dim = 6;              ///< body-frame translation [m] and rotation vector [rad] over the interval
  double sample_period_s = 0.005;  ///< IMU period the model was trained at
  double interval_s = 0.05;        ///< radar interval it predicts over
  LstmDirection forward, backward;
  Eigen::VectorXd bn_mean, bn_var, bn_gamma, bn_beta;  ///< 2H, eval-mode batch norm
  double bn_eps = 1e-5;
  Eigen::MatrixXd head_w;  ///< output x (2H + extra)
  Eigen::VectorXd head_b;
  Eigen::VectorXd in_mean, in_std, extra_mean, extra_std, out_mean, out_std;

  /// Forward pass. `window` holds `window` samples of input_dim values, oldest first; returns the
  /// de-normalised output (output_dim values).
  Eigen::VectorXd predict(const std::vector<Eigen::VectorXd>& window, const Eigen::VectorXd& extra) const;
  /// Number of parameters (weights and biases).
  std::size_t parameters() const;
  /// Throws Error unless every block has the shape the header fields imply and every value is finite.
  void validate(const std::string& name) const;
};

/// The network compiled for inference: weights in float (the precision the file stores and the network was
/// trained in), a window's input terms as one matrix product, the gates as Eigen's vectorised logistic and
/// tanh. Agrees with LstmMotionNet::predict (the double reference) to float precision, 3x faster (bench_pipeline).
class LstmInference {
 public:
  explicit LstmInference(LstmMotionNet net);
  /// As LstmMotionNet::predict.
  Eigen::VectorXd predict(const std::vector<Eigen::VectorXd>& window, const Eigen::VectorXd& extra) const;
  const LstmMotionNet& net() const { return net_; }

 private:
  struct Direction {
    Eigen::MatrixXf w_ih, w_hh;
    Eigen::VectorXf b;
  };
  Eigen::VectorXf run(const Direction& d, const Eigen::MatrixXf& x, bool reverse) const;
  LstmMotionNet net_;
  Direction forward_, backward_;
  Eigen::VectorXf in_mean_, in_std_inv_;
};

/// Reads a model file; a wrong magic word, version, shape, non-finite value, truncation or checksum is an
/// Error naming the file and what is wrong.
LstmMotionNet read_lstm_model(const std::string& path);
/// Writes a model file (what read_lstm_model reads back bit for bit in float32).
void write_lstm_model(const std::string& path, const LstmMotionNet& net);

/// The UKF transition with the learned model: rotation from the bias-compensated gyro (as the others),
/// position from the network's body-frame translation, evaluated once per step at the filter mean and
/// moved to each sigma point by its velocity difference times dt (first order in the velocity input).
class LstmMotionModel : public MotionModel {
 public:
  /// velocity_clamp_sigma: the velocity input is clamped to this many sigma of the training runs' (begin_step)
  explicit LstmMotionModel(LstmMotionNet net, double velocity_clamp_sigma = 4.0);
  std::string name() const override { return "lstm"; }
  void begin_step(const NavState& mean, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) override;
  NavState propagate(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) const override;
  /// The predicted displacement over the interval, as a velocity, on the axes whose output the network
  /// draws from the IMU window rather than from its velocity input (input_sensitivity's row below
  /// kIndependentSensitivity): trained on ground vehicles, the network predicts their lateral and vertical
  /// motion from the IMU alone, which no other measurement of the pipeline observes.
  std::optional<BodyVelocityObservation> velocity_observation() const override;
  bool observes_velocity() const override { return independent_[0] || independent_[1] || independent_[2]; }
  bool rides_on_floor() const override { return true; }
  const LstmMotionNet& net() const { return inference_.net(); }
  Eigen::Vector2d trained_tilt_rate_sigma() const override { return net().in_std.head<2>(); }
  /// d(predicted body translation / interval) / d(velocity input): exact, the head is linear in the input.
  const Eigen::Matrix3d& input_sensitivity() const { return sensitivity_; }
  static constexpr double kIndependentSensitivity = 0.1;

 private:
  LstmInference inference_;  // the network, compiled
  bool ready_ = false;  // a prediction for the current step exists
  Eigen::Vector3d dp_body_ = Eigen::Vector3d::Zero(), v_mean_body_ = Eigen::Vector3d::Zero();
  double dt_ = 0.0;  // this step's interval [s]
  double clamp_sigma_ = 4.0;
  Eigen::Matrix3d sensitivity_ = Eigen::Matrix3d::Zero();
  std::array<bool, 3> independent_{{false, false, false}};  // axes predicted from the IMU alone
};

/// The network's input window for an interval ending at t1: the last `window` samples at or before t1
/// (the first one repeated when fewer exist). Empty imu: an empty window.
std::vector<Eigen::VectorXd> imu_window(const std::vector<BodyImu>& imu, TimeNs t1, int window);

}  // namespace mrio
