#include "estimator/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "estimator/error.hpp"
#include "estimator/geometry.hpp"
#include "estimator/lstm_motion.hpp"

namespace mrio {

namespace {

// Mean body-frame specific force and rate of the samples stamped in [t0, t1].
struct ImuMean {
  Eigen::Vector3d accel = Eigen::Vector3d::Zero(), gyro = Eigen::Vector3d::Zero();
  int n = 0;
  double duration_s = 0.0;  ///< t1 - t0
};

ImuMean mean_imu(const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) {
  ImuMean m;
  m.duration_s = ns_to_seconds(t1 - t0);
  for (auto it = std::lower_bound(imu.begin(), imu.end(), t0, [](const BodyImu&s, TimeNs t) { return s.t < t; });
       it != imu.end() && it->t <= t1; ++it) {
    m.accel += it->accel;
    m.gyro += it->gyro;
    ++m.n;
  }
  if (m.n > 0) {
    m.accel /= m.n;
    m.gyro /= m.n;
  }
  return m;
}

}  // namespace

std::string default_motion_model_file() {
  return MRIO_DEFAULT_MOTION_MODEL;
}

std::vector<std::string> known_variants() {
  return {"milli-rio", "milli-rio-doppler", "icp", "cv", "imu-only", "no-association"};
}

PipelineConfig variant_config(const std::string& name, const PipelineConfig& base) {
  PipelineConfig c = base;
  c.variant = name;
  // The radar variants keep the base's motion model (the learned one unless a config says otherwise), so
  // that the ablations differ from milli-rio in one thing each.
  if (name == "milli-rio") {
    // as configured
  } else if (name == "cv") {
    c.motion_model = "constant-velocity";
  } else if (name == "icp") {
    c.matcher.type = MatcherType::kIcp;
  } else if (name == "imu-only") {
    c.use_matcher = false;
    c.standstill.enabled = false;  // standstill is read from the radar's Doppler
    c.motion_model = "imu-integration";
  } else if (name == "no-association") {
    c.use_association = false;
  } else if (name == "milli-rio-doppler") {
    c.use_doppler = true;
  } else {
    std::string list;
    for (const auto& v : known_variants()) list += (list.empty() ? "" : ", ") + v;
    throw Error("unknown variant '" + name + "' (known: " + list + ")");
  }
  return c;
}

OdometryPipeline::OdometryPipeline(const PipelineConfig& config) : config_(config), ukf_(config.ukf) {
  if (config_.motion_model == "constant-velocity") {
    model_ = std::make_unique<ConstantVelocityModel>();
  } else if (config_.motion_model == "imu-integration") {
    model_ = std::make_unique<ImuIntegrationModel>(config_.gravity_mps2);
    model_integrates_imu_ = true;
  } else if (config_.motion_model == "lstm") {
    model_ = std::make_unique<LstmMotionModel>(
        read_lstm_model(config_.motion_model_file.empty() ? default_motion_model_file() : config_.motion_model_file));
  } else {
    throw Error("unknown motion model '" + config_.motion_model + "' (constant-velocity, imu-integration, lstm)");
  }
  matcher_ = std::make_unique<ScanMatcher>(config_.matcher);
}

OdometryPipeline::~OdometryPipeline() = default;

std::vector<Eigen::Vector3d> OdometryPipeline::map_points() const {
  return matcher_->map_points();
}

void OdometryPipeline::feed_imu(const ImuSample& s) {
  if (!s.gyro.allFinite() || !s.accel.allFinite()) {
    ++stats_.non_finite_imu;
    return;
  }
  if (initialised_ && s.t < last_time_ - config_.reorder_window) {
    ++stats_.out_of_order_imu;
    return;
  }
  BodyImu b = s;
  const Eigen::Matrix3d& R_bi = config_.rig.T_body_imu.linear();
  b.gyro = R_bi * s.gyro;
  b.accel = R_bi * s.accel;
  auto it = std::upper_bound(imu_.begin(), imu_.end(), b.t, [](TimeNs t, const BodyImu& x) { return t < x.t; });
  if (it != imu_.begin() && (it - 1)->t == b.t) return;  // duplicate stamp
  if (it != imu_.end()) ++stats_.out_of_order_imu;       // late but inside the window: still used
  if (it == imu_.end() && !imu_.empty() && b.t - imu_.back().t > config_.max_imu_gap) ++stats_.imu_gaps;
  imu_.insert(it, b);
}

std::vector<PoseEstimate> OdometryPipeline::feed_radar(const RadarScan& scan) {
  if ((initialised_ && scan.t <= last_time_) ||
      (!pending_.empty() && scan.t < pending_.back().t - config_.reorder_window)) {
    ++stats_.out_of_order_scans;
    return drain(false);
  }
  RadarScan clean;
  clean.t = scan.t;
  clean.frame = scan.frame;
  for (const auto& d : scan.detections) {
    if (d.p_radar.allFinite() && std::isfinite(d.doppler_mps) && std::isfinite(d.snr_db) && d.p_radar.norm() > 0.0) {
      clean.detections.push_back(d);
    } else {
      ++stats_.non_finite_points;
    }
  }
  auto it =
      std::upper_bound(pending_.begin(), pending_.end(), clean.t, [](TimeNs t, const RadarScan& s) { return t < s.t; });
  pending_.insert(it, std::move(clean));
  return drain(false);
}

std::vector<PoseEstimate> OdometryPipeline::flush() {
  return drain(true);
}

std::vector<PoseEstimate> OdometryPipeline::drain(bool force) {
  std::vector<PoseEstimate> out;
  while (!pending_.empty()) {
    const TimeNs t = pending_.front().t;
    const bool covered = !imu_.empty() && imu_.back().t >= t;
    const bool stale = pending_.back().t - t > config_.reorder_window;
    if (!force && !covered && !stale) break;
    RadarScan s = std::move(pending_.front());
    pending_.pop_front();
    if (initialised_ && s.t <= last_time_) {
      ++stats_.out_of_order_scans;
      continue;
    }
    out.push_back(process(std::move(s)));
  }
  return out;
}

void OdometryPipeline::initialise(TimeNs t) {
  // Roll and pitch from the mean specific force of the first samples (at rest it points up), yaw zero.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& s : imu_) {
    if (s.t > t || n >= config_.static_init_samples) break;
    f += s.accel;
    ++n;
  }
  NavState x;
  if (n > 0 && f.norm() > 1e-6) {
    const Eigen::Vector3d up_body = f.normalized();
    x.q_world_body = Eigen::Quaterniond::FromTwoVectors(up_body, Eigen::Vector3d::UnitZ());
  }
  const FilterNoiseConfig& nc = config_.noise;
  StateVec sig;
  sig << Eigen::Vector3d::Constant(nc.initial_position_sigma), Eigen::Vector3d::Constant(nc.initial_rotation_sigma),
      Eigen::Vector3d::Constant(nc.initial_velocity_sigma), Eigen::Vector3d::Constant(nc.initial_gyro_bias_sigma);
  StateCov P = sig.cwiseAbs2().asDiagonal();
  // The first pose defines the world's heading, so yaw starts (nearly) certain; roll and pitch carry the
  // accelerometer's uncertainty. Both are set about world axes and carried into the body tangent space.
  const Eigen::Matrix3d R = x.q_world_body.toRotationMatrix();
  const Eigen::Vector3d rot_var(nc.initial_rotation_sigma * nc.initial_rotation_sigma,
                                nc.initial_rotation_sigma * nc.initial_rotation_sigma,
                                nc.initial_yaw_sigma * nc.initial_yaw_sigma);
  P.block<3, 3>(3, 3) = R.transpose() * rot_var.asDiagonal() * R;
  ukf_.reset(x, P);
  initialised_ = true;
}

bool shows_standstill(const RadarScan& scan, const StandstillConfig& c) {
  int n = 0, still = 0;
  for (const auto& d : scan.detections) {
    if (d.snr_db < c.min_snr_db) continue;
    ++n;
    if (std::abs(d.doppler_mps) <= c.max_doppler_mps) ++still;
  }
  return n >= c.min_points && still >= c.min_fraction * n;
}

bool OdometryPipeline::standstill_update(const Eigen::Vector3d& mean_gyro, double duration_s) {
  const StandstillConfig& c = config_.standstill;
  const auto hv = [](const NavState& x) -> Eigen::VectorXd { return x.v_world; };
  const double sv2 = c.velocity_sigma_mps * c.velocity_sigma_mps;
  if (!ukf_.update_vector(hv, Eigen::VectorXd(Eigen::Vector3d::Zero()),
                          Eigen::MatrixXd(sv2 * Eigen::Matrix3d::Identity()), c.gate_chi2)
           .accepted)
    return false;
  if (duration_s > 0.0) {
    // At standstill the mean rate about world-vertical is the bias seen through the attitude.
    const auto hw = [&](const NavState& x) -> Eigen::VectorXd {
      return Eigen::VectorXd::Constant(1, (x.q_world_body * (mean_gyro - x.b_g)).z());
    };
    const double sg = config_.noise.gyro_noise_density;
    const double sw2 = sg * sg / duration_s + c.yaw_rate_sigma_radps * c.yaw_rate_sigma_radps;
    ukf_.update_vector(hw, Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Constant(1, 1, sw2), c.gate_chi2);
  }
  return true;
}

PoseEstimate OdometryPipeline::process(RadarScan scan) {
  const auto t_start = std::chrono::steady_clock::now();
  ++stats_.scans;
  if (scan.detections.empty()) ++stats_.empty_scans;
  PoseEstimate est;
  est.t = scan.t;
  est.points = static_cast<int>(scan.detections.size());
  const Eigen::Isometry3d& T_br = config_.rig.T_body_radar;
  const FilterNoiseConfig& nc = config_.noise;

  if (!initialised_) {
    initialise(scan.t);
  } else {
    const TimeNs t0 = last_time_, t1 = scan.t;
    const double dt = ns_to_seconds(t1 - t0);
    const bool imu_velocity = config_.imu_velocity && !model_integrates_imu_;
    const double a_density = imu_velocity || model_integrates_imu_ ? nc.imu_velocity_density : nc.acceleration_density;
    StateVec q;
    q << Eigen::Vector3d::Constant(nc.position_density * nc.position_density * dt),
        Eigen::Vector3d::Constant(nc.gyro_noise_density * nc.gyro_noise_density * dt),
        Eigen::Vector3d::Constant(a_density * a_density * dt),
        Eigen::Vector3d::Constant(nc.gyro_bias_random_walk * nc.gyro_bias_random_walk * dt);
    const Eigen::Isometry3d T_wb_prev = ukf_.state().T_world_body();
    // At standstill the position holds instead of following the motion model: the learned one was trained
    // on motion and drifts 4.5 cm/s at rest. A start from rest shows no Doppler until the speed passes half a Doppler
    // bin (0.14 m/s on the shipped .cfg, 0.3 s into a 0.5 m/s^2 start), so the accelerometer must agree: no horizontal
    // acceleration.
    const ImuMean imu_mean = mean_imu(imu_, t0, t1);
    const Eigen::Vector3d a_world =
        ukf_.state().q_world_body * imu_mean.accel - Eigen::Vector3d(0.0, 0.0, config_.gravity_mps2);
    // Turning in place shows no Doppler either (the radar's lever arm is short): the gyro must agree too.
    const double yaw_rate = (ukf_.state().q_world_body * (imu_mean.gyro - ukf_.state().b_g)).z();
    const bool still = config_.standstill.enabled && imu_mean.n > 0 &&
                       a_world.head<2>().norm() <= config_.standstill.max_horizontal_accel_mps2 &&
                       std::abs(yaw_rate) <= config_.standstill.max_yaw_rate_radps &&
                       shows_standstill(scan, config_.standstill);
    model_->begin_step(ukf_.state(), imu_, t0, t1);
    ukf_.predict(
        [&](const NavState& x) {
          NavState y = model_->propagate(x, imu_, t0, t1);
          if (still) y.p_world = x.p_world;
          if (imu_velocity) y.v_world = integrate_velocity(x, imu_, t0, t1, config_.gravity_mps2);
          return y;
        },
        StateCov(q.asDiagonal()));

    if (config_.learned_velocity) {
      if (const auto o = model_->velocity_observation()) {
        // S picks the observed body axes.
        Eigen::MatrixXd S(0, 3);
        for (int i = 0; i < 3; ++i) {
          if (!o->axes[static_cast<std::size_t>(i)]) continue;
          S.conservativeResize(S.rows() + 1, 3);
          S.row(S.rows() - 1) = Eigen::RowVector3d::Unit(i);
        }
        const Eigen::Index k = S.rows();
        const auto h = [&](const NavState& x) -> Eigen::VectorXd {
          return S * (x.q_world_body.conjugate() * x.v_world);
        };
        const double s2 = config_.learned_velocity_sigma_mps * config_.learned_velocity_sigma_mps;
        // No gate: the model's prediction is never an outlier the way a radar return can be, and a gate
        // would lock out the correction once the filter's velocity had wandered.
        if (ukf_.update_vector(h, S * o->v_body, s2 * Eigen::MatrixXd::Identity(k, k),
                               std::numeric_limits<double>::infinity())
                .accepted)
          ++stats_.learned_velocity_updates;
      }
    }

    if (config_.use_gravity && imu_mean.n > 0) {
      // Mean specific force over the interval, modelled as gravity seen in the body plus the centripetal
      // term omega x v: roll and pitch stay tied to gravity (radar alone observes them weakly, and every
      // degree of tilt lifts points 9 cm at 5 m). Longitudinal acceleration is left as noise.
      const double g = config_.gravity_mps2;
      // The centripetal term takes the gyro bias at its mean: through it a lateral specific force of
      // 0.003 m/s^2 (a 0.02 deg roll error) would read as 0.0075 rad/s of yaw-rate bias at 0.4 m/s.
      const Eigen::Vector3d w_true = imu_mean.gyro - ukf_.state().b_g;
      const auto h = [&](const NavState& x) -> Eigen::VectorXd {
        const Eigen::Vector3d v_body = x.q_world_body.conjugate() * x.v_world;
        return Eigen::Vector3d(x.q_world_body.conjugate() * Eigen::Vector3d(0.0, 0.0, g) + w_true.cross(v_body));
      };
      const double s2 = config_.gravity_sigma_mps2 * config_.gravity_sigma_mps2;
      ukf_.update_vector(h, Eigen::VectorXd(imu_mean.accel), Eigen::MatrixXd(s2 * Eigen::Matrix3d::Identity()),
                         config_.gravity_gate_chi2);
    }

    if (still && standstill_update(imu_mean.gyro, imu_mean.duration_s)) {
      est.standstill = true;
      ++stats_.standstill_updates;
    }

    if (config_.use_doppler) {
      // Radar velocity in the radar frame predicted from the state: R_br^T (R_wb^T v + omega x r_br).
      const EgoVelocityResult ev = estimate_ego_velocity(scan, config_.doppler, scan.frame);
      if (ev.valid && !imu_.empty()) {
        const Eigen::Vector3d gyro = imu_.back().gyro;
        const Eigen::Matrix3d R_rb = T_br.linear().transpose();
        const Eigen::Vector3d r_br = T_br.translation();
        // The vertical component is unreliable (elevation is coarse on this array, so its error far
        // exceeds the least-squares covariance): it is used only with its own inflation, or dropped.
        const bool vertical = config_.doppler_vertical_scale > 0.0;
        const auto h = [&](const NavState& x) -> Eigen::VectorXd {
          const Eigen::Vector3d w = gyro - x.b_g;
          const Eigen::Vector3d v = R_rb * (x.q_world_body.conjugate() * x.v_world + w.cross(r_br));
          return vertical ? Eigen::VectorXd(v) : Eigen::VectorXd(v.head<2>());
        };
        Eigen::Matrix3d R3 = config_.doppler_covariance_scale * ev.covariance;
        R3.row(2) *= std::sqrt(std::max(config_.doppler_vertical_scale, 1.0));
        R3.col(2) *= std::sqrt(std::max(config_.doppler_vertical_scale, 1.0));
        const Eigen::MatrixXd R = vertical ? Eigen::MatrixXd(R3) : Eigen::MatrixXd(R3.topLeftCorner<2, 2>());
        const Eigen::VectorXd z = vertical ? Eigen::VectorXd(ev.v_radar) : Eigen::VectorXd(ev.v_radar.head<2>());
        const double gate = vertical ? config_.doppler_gate_chi2 + 2.45 : config_.doppler_gate_chi2;  // 3 vs 2 dof
        if (ukf_.update_vector(h, z, R, gate).accepted) ++stats_.doppler_updates;
      }
    }

    // Points to register: the associated ones (or all of them for the no-association ablation). The map
    // takes every point: radar maps are sparse, and ghosts do not pile up where the walls are.
    std::vector<Eigen::Vector3d> pts_body, all_body;
    std::vector<Eigen::Matrix3d> pts_cov;
    for (const auto& d : scan.detections) {
      if (d.snr_db >= config_.association.min_intensity_db) all_body.push_back(T_br * d.p_radar);
    }
    const auto use_point = [&](const RadarDetection& d) {
      pts_body.push_back(T_br * d.p_radar);
      pts_cov.push_back(T_br.linear() * radar_point_covariance(d.p_radar, config_.matcher.point_noise) *
                        T_br.linear().transpose());
    };
    if (config_.use_association && previous_) {
      const Eigen::Isometry3d T_wr_prev = T_wb_prev * T_br;
      const Eigen::Isometry3d T_wr_pred = ukf_.state().T_world_body() * T_br;
      const AssociationResult a =
          associate_scans(*previous_, scan, config_.association, T_wr_pred.inverse() * T_wr_prev);
      est.matches = a.matches;
      for (const auto& m : a.matches) use_point(scan.detections[static_cast<std::size_t>(m.current)]);
    } else {
      for (const auto& d : scan.detections) use_point(d);
    }

    if (config_.use_matcher) {
      const ScanMatchResult r = matcher_->match(pts_body, ukf_.state().T_world_body(), pts_cov);
      if (r.converged) {
        Matrix6d R = r.covariance;
        for (int i = 0; i < 3; ++i) {
          R(i, i) = std::max(R(i, i), nc.measurement_position_floor * nc.measurement_position_floor);
          R(3 + i, 3 + i) = std::max(R(3 + i, 3 + i), nc.measurement_rotation_floor * nc.measurement_rotation_floor);
        }
        // World-vertical position from sparse radar is weak (coarse elevation): floor its variance apart.
        R(2, 2) = std::max(R(2, 2), nc.measurement_vertical_floor * nc.measurement_vertical_floor);
        const UpdateResult u = ukf_.update_pose(r.T_world_body, R);
        est.matched = u.accepted;
        est.mahalanobis2 = u.mahalanobis2;
        if (!u.accepted) ++stats_.gated_updates;
      } else {
        ++stats_.matcher_failures;
      }
      if (matcher_->maybe_add_keyframe(config_.map_all_points || !config_.use_association ? all_body : pts_body,
                                       ukf_.state().T_world_body(), ns_to_seconds(scan.t)))
        ++stats_.keyframes;
    }
  }
  if (config_.use_matcher && !matcher_->has_map()) {
    // The first scan (or a run that has not yet matched anything) seeds the map with every point.
    std::vector<Eigen::Vector3d> all;
    for (const auto& d : scan.detections) all.push_back(T_br * d.p_radar);
    if (matcher_->maybe_add_keyframe(all, ukf_.state().T_world_body(), ns_to_seconds(scan.t))) ++stats_.keyframes;
  }
  last_time_ = scan.t;
  previous_ = std::move(scan);
  // Keep one second of IMU history behind the filter time (the motion models look back to t0).
  const TimeNs keep = last_time_ - kNsPerSecond;
  auto first_kept =
      std::lower_bound(imu_.begin(), imu_.end(), keep, [](const BodyImu& s, TimeNs t) { return s.t < t; });
  if (first_kept != imu_.begin()) imu_.erase(imu_.begin(), first_kept - 1);
  est.T_world_body = ukf_.state().T_world_body();
  est.covariance = ukf_.covariance().topLeftCorner<6, 6>();
  est.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return est;
}

}  // namespace mrio
