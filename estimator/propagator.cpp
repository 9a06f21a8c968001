#include "estimator/propagator.hpp"

#include <algorithm>

namespace mrio {

Propagator::Propagator(std::unique_ptr<MotionModel> model, const FilterNoiseConfig& noise, const StateConfig& state,
                       bool imu_velocity, double gravity_mps2, const Eigen::Vector3d& imu_lever_body)
    : model_(std::move(model)),
      noise_(noise),
      state_(state),
      imu_velocity_asked_(imu_velocity),
      g_(gravity_mps2),
      lever_(imu_lever_body) {
  model_integrates_imu_ = model_->integrates_accelerometer();
  imu_velocity_ = imu_velocity_asked_ && !model_integrates_imu_;
}

std::unique_ptr<MotionModel> Propagator::replace_model(std::unique_ptr<MotionModel> model) {
  std::swap(model, model_);
  model_integrates_imu_ = model_->integrates_accelerometer();
  imu_velocity_ = imu_velocity_asked_ && !model_integrates_imu_;
  return model;
}

ImuInsert Propagator::insert(const BodyImu& b) {
  auto it = std::upper_bound(imu_.begin(), imu_.end(), b.t, [](TimeNs t, const BodyImu& x) { return t < x.t; });
  if (it != imu_.begin() && (it - 1)->t == b.t) return ImuInsert::kDuplicate;
  const bool late = it != imu_.end();
  imu_.insert(it, b);
  return late ? ImuInsert::kLate : ImuInsert::kAppended;
}

void Propagator::trim_before(TimeNs t) {
  auto first_kept = std::lower_bound(imu_.begin(), imu_.end(), t, [](const BodyImu& s, TimeNs x) { return s.t < x; });
  if (first_kept != imu_.begin()) imu_.erase(imu_.begin(), first_kept - 1);
}

ImuMean Propagator::mean(TimeNs t0, TimeNs t1) const {
  ImuMean m;
  m.duration_s = ns_to_seconds(t1 - t0);
  const auto first = std::lower_bound(imu_.begin(), imu_.end(), t0, [](const BodyImu& s, TimeNs t) { return s.t < t; });
  auto last = first;
  const bool lever = !lever_.isZero();
  Eigen::Vector3d centripetal = Eigen::Vector3d::Zero();
  for (auto it = first; it != imu_.end() && it->t <= t1; ++it) {
    m.accel += it->accel;
    m.gyro += it->gyro;
    if (lever) centripetal += it->gyro.cross(it->gyro.cross(lever_));
    last = it;
    ++m.n;
  }
  if (m.n > 0) {
    m.accel /= m.n;
    m.gyro /= m.n;
  }
  if (m.n > 0 && lever) {
    m.accel -= centripetal / m.n;
    if (last->t > first->t) m.accel -= ((last->gyro - first->gyro) / ns_to_seconds(last->t - first->t)).cross(lever_);
  }
  return m;
}

BodyImu Propagator::at(TimeNs t) const {
  return imu_.empty() ? BodyImu{} : sample_in_force(imu_, t);
}

StateCov Propagator::process_noise(const StateLayout& L, double dt) const {
  const FilterNoiseConfig& nc = noise_;
  const double a_density = imu_velocity_ || model_integrates_imu_ ? nc.imu_velocity_density : nc.acceleration_density;
  const StateVec density =
      per_block(L, {nc.position_density, nc.gyro_noise_density, a_density, nc.gyro_bias_random_walk,
                    state_.accel_bias_random_walk, state_.time_offset_random_walk,
                    state_.extrinsic_rotation_random_walk, state_.extrinsic_translation_random_walk,
                    state_.baro_bias_random_walk, 0.0});
  return StateVec(density.cwiseAbs2() * dt).asDiagonal();
}

Eigen::Vector2d followed_floor_slope(const Eigen::Quaterniond& q_world_body, const Eigen::Vector3d& floor_up_body,
                                     double from, double blend) {
  const Eigen::Vector3d n = q_world_body * floor_up_body;
  if (n.z() < 0.5 * n.norm()) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d grad = -n.head<2>() / n.z();
  const double u = std::clamp((grad.norm() - from) / std::max(blend, 1e-9), 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u) * grad;
}

bool floor_located(const Ukf& ukf) {
  const int o = ukf.layout().offset(StateBlock::kFloorHeight);
  return o >= 0 && ukf.covariance()(o, o) < 0.25 * kFloorUnknownSigma * kFloorUnknownSigma;
}

void Propagator::propagate(Ukf& ukf, TimeNs t0, TimeNs t1, bool hold_position) {
  model_->begin_step(ukf.state(), imu_, t0, t1);
  const Eigen::Vector2d p0 = ukf.state().p_world.head<2>();
  const bool climb = ukf.layout().has(StateBlock::kMapClimb);
  // Each sigma point's floor follows the slope its own attitude says (so the attitude's uncertainty beyond the
  // threshold reaches the floor's), along the step its own position took.
  const bool follow = state_.floor_follows_slope && ukf.layout().has(StateBlock::kFloorHeight) &&
                      model_->rides_on_floor() && !floor_up_body_.isZero();
  // A body that rides on the located floor: its height moves with the floor's, so its own process noise leaves it.
  const bool ride = state_.ride_on_floor && model_->rides_on_floor() && floor_located(ukf);
  StateCov Q = process_noise(ukf.layout(), ns_to_seconds(t1 - t0));
  const int oz = ukf.layout().offset(StateBlock::kPosition) + 2;
  if (ride) Q(oz, oz) = 0.0;
  ukf.predict(
      [&](const NavState& x) {
        NavState y = model_->propagate(x, imu_, t0, t1);
        if (hold_position) y.p_world = x.p_world;
        if (imu_velocity_) y.v_world = integrate_velocity(x, imu_, t0, t1, g_, lever_);
        if (climb) {
          // The distance moved along the radar's horizontal boresight, signed by where its up axis points.
          const Eigen::Matrix3d R_wr = (x.q_world_body * x.q_body_radar).toRotationMatrix();
          const Eigen::Vector2d f = R_wr.col(0).head<2>();
          if (f.norm() > 0.1)
            y.map_height_m += x.map_climb * (y.p_world - x.p_world).head<2>().dot(f.normalized()) * R_wr(2, 2);
        }
        if (follow)
          y.floor_height_m +=
              followed_floor_slope(x.q_world_body, floor_up_body_, state_.floor_slope_from, state_.floor_slope_blend)
                  .dot((y.p_world - x.p_world).head<2>());
        if (ride) y.p_world.z() = x.p_world.z() + (y.floor_height_m - x.floor_height_m);
        return y;
      },
      Q);
  // The map height and the floor walk per metre the mean moved (the learned model moves it without the state's
  // velocity).
  const double moved = (ukf.state().p_world.head<2>() - p0).norm();
  if (ukf.layout().has(StateBlock::kMapHeight)) {
    const double q = state_.map_height_random_walk;
    ukf.add_variance(StateBlock::kMapHeight, q * q * moved);
    const double qc = state_.map_climb_random_walk;
    if (climb) ukf.add_variance(StateBlock::kMapClimb, qc * qc * moved);
  }
  if (ukf.layout().has(StateBlock::kFloorHeight)) {
    const double q = state_.floor_height_random_walk;
    // Riding, the floor's walk carries the body with it.
    if (ride)
      ukf.add_shared_variance(ukf.layout().offset(StateBlock::kFloorHeight), oz, q * q * moved);
    else
      ukf.add_variance(StateBlock::kFloorHeight, q * q * moved);
  }
}

}  // namespace mrio
