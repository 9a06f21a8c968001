#pragma once
/// Motion models: the transition f of the UKF between two radar frames. The rotation always integrates the
/// bias-compensated gyro; the models differ in how position (and velocity) move.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimator/types.hpp"
#include "estimator/state.hpp"

namespace mrio {

/// An IMU reading already rotated into the body frame.
using BodyImu = ImuSample;

/// Body-frame velocity a motion model predicts from the IMU alone (not echoed from the filter's velocity),
/// on the axes where it does so: a measurement for the filter.
struct BodyVelocityObservation {
  Eigen::Vector3d v_body = Eigen::Vector3d::Zero();  ///< mean over the interval [m/s]
  std::array<bool, 3> axes{{false, false, false}};   ///< which components are observed
};

/// One transition of a sigma point from t0 to t1, given body-frame IMU samples around that interval.
class MotionModel {
 public:
  virtual ~MotionModel() = default;
  virtual std::string name() const = 0;
  /// Called once per prediction, with the filter mean, before propagate() runs on the sigma points.
  virtual void begin_step(const NavState& /*mean*/, const std::vector<BodyImu>& /*imu*/, TimeNs /*t0*/, TimeNs /*t1*/) {
  }
  virtual NavState propagate(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) const = 0;
  /// After begin_step: the velocity this step's prediction implies on the axes where it does not depend on
  /// the filter's own velocity (none for the physical models).
  virtual std::optional<BodyVelocityObservation> velocity_observation() const { return std::nullopt; }
  /// Whether velocity_observation() ever offers anything (fixed for a model: its observed axes).
  virtual bool observes_velocity() const { return false; }
  /// Whether the platform the model describes rides on the floor, its body frame parallel to it (the learned
  /// model's wheeled training runs): the floor's height may then follow the slope the attitude says.
  virtual bool rides_on_floor() const { return false; }
  /// Whether propagate() itself integrates the accelerometer into the velocity (the strapdown model); the
  /// propagator then leaves the velocity to it.
  virtual bool integrates_accelerometer() const { return false; }
  /// The sigma of the body x and y rates (roll, pitch) in the data the model was trained on [rad/s] (zero
  /// for the physical models, which were not trained on anything).
  virtual Eigen::Vector2d trained_tilt_rate_sigma() const { return Eigen::Vector2d::Zero(); }
};

/// q <- q * prod exp((omega_k - b_g) dt_k) over [t0, t1] (piecewise-constant gyro, samples held forward).
Eigen::Quaterniond integrate_gyro(const Eigen::Quaterniond& q, const Eigen::Vector3d& b_g,
                                  const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1);

/// v <- v + sum (R(t) (f - b_a) + g) dt over [t0, t1], R from the bias-compensated gyro: the accelerometer's
/// velocity, for the motion models that leave v to the filter. An IMU at `imu_lever_body` (its position in the
/// body frame) senses the acceleration of that point: its velocity v + R (omega x r) is what integrates, so
/// the body origin's comes back as v(t1) = v(t0) + R0 (omega0 x r) + sum (...) dt - R1 (omega1 x r), with the
/// gyro in force at t0 and at t1 (no differentiated gyro, no angular acceleration needed).
Eigen::Vector3d integrate_velocity(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1,
                                   double gravity_mps2,
                                   const Eigen::Vector3d& imu_lever_body = Eigen::Vector3d::Zero());

/// The sample in force at t: the last one at or before it, or the first (imu must not be empty).
const BodyImu& sample_in_force(const std::vector<BodyImu>& imu, TimeNs t);

/// (omega(t) - b_g) x r: the velocity in the body frame of a point at r relative to the body origin, with the
/// gyro sample in force at t (the last at or before it, or the first).
Eigen::Vector3d lever_arm_velocity(const std::vector<BodyImu>& imu, TimeNs t, const Eigen::Vector3d& b_g,
                                   const Eigen::Vector3d& r_body);

/// The paper's baseline: p <- p + v dt (v, b_g constant).
class ConstantVelocityModel : public MotionModel {
 public:
  std::string name() const override { return "constant-velocity"; }
  NavState propagate(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) const override;
};

/// Strapdown: velocity and position from the accelerometer (v += (R f + g) dt); the paper's IMU-only ablation.
class ImuIntegrationModel : public MotionModel {
 public:
  /// `imu_lever_body`: where the IMU sits in the body frame (T_body_imu's translation); the point it senses.
  explicit ImuIntegrationModel(double gravity_mps2 = 9.81,
                               const Eigen::Vector3d& imu_lever_body = Eigen::Vector3d::Zero())
      : g_(gravity_mps2), lever_(imu_lever_body) {}
  std::string name() const override { return "imu-integration"; }
  NavState propagate(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) const override;
  bool integrates_accelerometer() const override { return true; }

 private:
  double g_;
  Eigen::Vector3d lever_;
};

}  // namespace mrio
