#include "estimator/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "estimator/data_files.hpp"
#include "estimator/error.hpp"
#include "estimator/lstm_motion.hpp"

namespace mrio {

std::string default_motion_model_file() {
  return shipped_file(kShippedMotionModel);
}

std::vector<std::string> known_variants() {
  return {"milli-rio", "milli-rio-doppler", "icp", "cv", "imu-only", "no-association", "doppler-imu"};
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
    c.registration.enabled = false;
    c.standstill.enabled = false;  // standstill is read from the radar's Doppler
    c.floor.enabled = false;       // and the floor from its points
    c.motion_model = "imu-integration";
  } else if (name == "no-association") {
    c.registration.use_association = false;
  } else if (name == "milli-rio-doppler") {
    c.doppler.enabled = true;
  } else if (name == "doppler-imu") {
    // ekf_rio's idea inside our filter: strapdown with the accelerometer's bias estimated, the scan's Doppler
    // ego-velocity as the velocity measurement, no map and no learned model.
    c.registration.enabled = false;
    c.doppler.enabled = true;
    c.floor.enabled = false;
    c.learned_velocity.enabled = false;
    c.motion_model = "imu-integration";
    c.state.accel_bias = true;
  } else {
    std::string list;
    for (const auto& v : known_variants()) list += (list.empty() ? "" : ", ") + v;
    throw Error("unknown variant '" + name + "' (known: " + list + ")");
  }
  return c;
}

namespace {

// Strapdown with the IMU at its place on the rig: the imu-integration model, and what the motion check falls back to.
std::unique_ptr<MotionModel> strapdown_model(const PipelineConfig& c) {
  return std::make_unique<ImuIntegrationModel>(c.gravity_mps2, c.rig.T_body_imu.translation());
}

std::unique_ptr<MotionModel> make_motion_model(const PipelineConfig& c) {
  if (c.motion_model == "constant-velocity") return std::make_unique<ConstantVelocityModel>();
  if (c.motion_model == "imu-integration") return strapdown_model(c);
  if (c.motion_model == "lstm")
    return std::make_unique<LstmMotionModel>(
        read_lstm_model(c.motion_model_file.empty() ? default_motion_model_file() : c.motion_model_file),
        c.doppler.enabled ? c.doppler.model_velocity_clamp_sigma : c.motion_model_velocity_clamp_sigma);
  throw Error("unknown motion model '" + c.motion_model + "' (constant-velocity, imu-integration, lstm)");
}

}  // namespace

namespace {
// The barometer's update needs its bias in the state, the floor's its height; the map's height is a state only
// where there is a map.
PipelineConfig with_derived_state(PipelineConfig c) {
  c.state.baro_bias = c.baro.enabled;
  c.state.floor_height = c.floor.enabled;
  c.state.map_height = c.state.map_height && c.registration.enabled;
  return c;
}
}  // namespace

OdometryPipeline::OdometryPipeline(const PipelineConfig& config)
    : config_(with_derived_state(config)),
      ukf_(config_.ukf, config_.state.layout()),
      propagator_(make_motion_model(config_), config_.noise, config_.state, config_.imu_velocity, config_.gravity_mps2,
                  config_.rig.T_body_imu.translation()),
      standstill_(std::make_unique<StandstillUpdater>(config_.standstill, config_.noise.gyro_noise_density)),
      baro_(config_.baro.reference_samples),
      health_(config_.health) {
  const auto own = [&](std::unique_ptr<Updater> u) {
    updaters_.push_back(u.get());
    owned_.push_back(std::move(u));
  };
  if (config_.learned_velocity.enabled)
    own(std::make_unique<LearnedVelocityUpdater>(config_.learned_velocity, propagator_.model()));
  if (config_.gravity.enabled) own(std::make_unique<GravityUpdater>(config_.gravity));
  if (config_.baro.enabled) own(std::make_unique<BaroUpdater>(config_.baro));
  if (config_.standstill.enabled) updaters_.push_back(standstill_.get());
  if (config_.doppler.enabled) {
    auto d = std::make_unique<DopplerVelocityUpdater>(config_.doppler);
    doppler_ = d.get();
    own(std::move(d));
  }
  if (config_.floor.enabled) own(std::make_unique<FloorUpdater>(config_.floor));
  // Only a model that predicts velocity from the IMU alone (the learned one) has something to check.
  if (config_.motion_check.enabled && propagator_.model().observes_velocity()) {
    motion_check_.emplace(config_.motion_check, propagator_.model().trained_tilt_rate_sigma());
    if (!config_.doppler.enabled) {
      doppler_standby_ = std::make_unique<DopplerVelocityUpdater>(config_.doppler);
      doppler_ = doppler_standby_.get();
    }
  }
  if (config_.registration.enabled) {
    registration_ = make_registration();
    updaters_.push_back(registration_.get());
  }
}

std::unique_ptr<RegistrationUpdater> OdometryPipeline::make_registration() const {
  RegistrationConfig rc = config_.registration;
  rc.gate_chi2 = config_.ukf.gate_chi2;
  return std::make_unique<RegistrationUpdater>(rc, config_.association, config_.matcher);
}

OdometryPipeline::~OdometryPipeline() = default;

std::vector<Eigen::Vector3d> OdometryPipeline::map_points() const {
  return registration_ ? registration_->matcher().map_points() : std::vector<Eigen::Vector3d>{};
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
  const bool gap = !propagator_.empty() && b.t - propagator_.newest() > config_.max_imu_gap;
  const ImuInsert r = propagator_.insert(b);
  if (r == ImuInsert::kLate) ++stats_.out_of_order_imu;  // late but inside the window: still used
  if (r == ImuInsert::kAppended && gap) ++stats_.imu_gaps;
}

void OdometryPipeline::feed_baro(const BaroSample& s) {
  if (!config_.baro.enabled) return;
  const bool had_reference = baro_.reference_pa().has_value();
  if (!baro_.insert(s)) {
    ++(s.valid() ? stats_.out_of_order_baro : stats_.non_finite_baro);
    return;
  }
  // Height 0 of the barometer is the filter's height where its reference was taken (0 before the filter starts).
  if (!had_reference && baro_.reference_pa()) baro_reference_height_ = initialised_ ? ukf_.state().p_world.z() : 0.0;
}

std::vector<PoseEstimate> OdometryPipeline::feed_radar(const RadarScan& scan) {
  if ((initialised_ && scan.t <= last_stamp_) ||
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

std::vector<PoseEstimate> OdometryPipeline::ready() {
  return drain(false);
}

std::vector<PoseEstimate> OdometryPipeline::flush() {
  return drain(true);
}

std::vector<PoseEstimate> OdometryPipeline::take_revised() {
  return std::exchange(revised_, {});
}

TimeNs OdometryPipeline::imu_time(TimeNs stamp) const {
  const double offset = initialised_ ? ukf_.state().time_offset_s : config_.state.initial_time_offset_s;
  return stamp - seconds_to_ns(offset);
}

std::vector<PoseEstimate> OdometryPipeline::drain(bool force) {
  std::vector<PoseEstimate> out;
  while (!pending_.empty()) {
    const TimeNs t = pending_.front().t;
    const bool covered = !propagator_.empty() && propagator_.newest() >= imu_time(t);
    const bool stale = pending_.back().t - t > config_.reorder_window;
    if (!force && !covered && !stale) break;
    RadarScan s = std::move(pending_.front());
    pending_.pop_front();
    if ((initialised_ && s.t <= last_stamp_) || (initialised_ && imu_time(s.t) <= last_time_)) {
      ++stats_.out_of_order_scans;
      continue;
    }
    if (!covered) ++stats_.scans_ahead_of_imu;
    out.push_back(process(std::move(s)));
  }
  return out;
}

void OdometryPipeline::initialise(TimeNs t) {
  // Roll and pitch from the mean specific force of the first samples (at rest it points up), yaw zero.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& s : propagator_.samples()) {
    if (s.t > t || n >= config_.static_init_samples) break;
    f += s.accel;
    ++n;
  }
  NavState x;
  if (n > 0 && f.norm() > 1e-6) x.q_world_body = Eigen::Quaterniond::FromTwoVectors(f.normalized(), Eigen::Vector3d::UnitZ());
  // The platform starts on a level floor: the body's up axis now is the floor's normal in the body frame.
  propagator_.set_floor_up_body(x.q_world_body.inverse() * Eigen::Vector3d::UnitZ());
  const StateConfig& sc = config_.state;
  x.time_offset_s = sc.initial_time_offset_s;
  x.q_body_radar = Eigen::Quaterniond(config_.rig.T_body_radar.linear()).normalized();
  x.p_body_radar = config_.rig.T_body_radar.translation();
  const FilterNoiseConfig& nc = config_.noise;
  const StateLayout& L = ukf_.layout();
  const StateVec sig = per_block(
      L, {nc.initial_position_sigma, nc.initial_rotation_sigma, nc.initial_velocity_sigma, nc.initial_gyro_bias_sigma,
          sc.initial_accel_bias_sigma_mps2, sc.initial_time_offset_sigma_s, sc.initial_extrinsic_rotation_sigma_rad,
          sc.initial_extrinsic_translation_sigma_m, sc.initial_baro_bias_sigma_m, sc.initial_map_height_sigma_m,
          sc.initial_map_climb_sigma, kFloorUnknownSigma});
  StateCov P = sig.cwiseAbs2().asDiagonal();
  // The first pose defines the world's heading, so yaw starts (nearly) certain; roll and pitch carry the
  // accelerometer's uncertainty. Both are set about world axes and carried into the body tangent space.
  const Eigen::Matrix3d R = x.q_world_body.toRotationMatrix();
  const double r2 = nc.initial_rotation_sigma * nc.initial_rotation_sigma;
  const Eigen::Vector3d rot_var(r2, r2, nc.initial_yaw_sigma * nc.initial_yaw_sigma);
  const int ia = L.offset(StateBlock::kAttitude);
  P.block<3, 3>(ia, ia) = R.transpose() * rot_var.asDiagonal() * R;
  ukf_.reset(x, P);
  initialised_ = true;
}

ScanContext OdometryPipeline::context(const RadarScan& scan) const {
  ScanContext c;
  c.scan = &scan;
  c.time_offset_s = initialised_ ? ukf_.state().time_offset_s : config_.state.initial_time_offset_s;
  c.t1 = imu_time(scan.t);
  c.t0 = initialised_ ? last_time_ : c.t1;
  c.imu_mean = propagator_.mean(c.t0, c.t1);
  c.imu = &propagator_.samples();
  c.imu_now = propagator_.at(c.t1);
  c.gravity_mps2 = config_.gravity_mps2;
  c.T_world_body_prev = ukf_.state().T_world_body();
  c.T_body_radar = initialised_ ? ukf_.state().T_body_radar() : config_.rig.T_body_radar;
  // At standstill the position holds instead of following the motion model: the learned one was trained on
  // motion and drifts 4.5 cm/s at rest.
  const Stillness still = initialised_ ? standstill_->classify(scan, c.imu_mean, ukf_.state(), config_.gravity_mps2,
                                                              c.imu, c.t0, c.t1)
                                       : Stillness::kMoving;
  c.standstill = still == Stillness::kStandstill;
  c.turning_in_place = still == Stillness::kTurningInPlace;
  if (config_.doppler.enabled) c.ego = estimate_ego_velocity(scan, doppler_config(), scan.frame);
  if (initialised_) c.baro = baro_.mean(c.t0, c.t1, baro_reference_height_);
  c.rides_on_floor = propagator_.model().rides_on_floor();
  const double window = config_.gravity.acceleration_window_s;
  if (window > 0.0 && !body_velocity_.empty()) {
    // The newest entry is the filter's velocity at t0; the oldest one at least a window before it, when the run
    // reaches that far back.
    const auto& [t_new, v_new] = body_velocity_.back();
    const TimeNs t_want = t_new - seconds_to_ns(window);
    auto it = std::upper_bound(body_velocity_.begin(), body_velocity_.end(), t_want,
                               [](TimeNs t, const auto& e) { return t < e.first; });
    if (it != body_velocity_.begin()) {
      --it;
      c.velocity_rate_body = (v_new - it->second) / ns_to_seconds(t_new - it->first);
    }
  }
  return c;
}

void OdometryPipeline::fall_back() {
  retired_model_ = propagator_.replace_model(strapdown_model(config_));
  motion_check_.reset();
  // The learned-velocity updater reads the retired model: it leaves the sequence (retired_model_ keeps what it
  // refers to alive). The Doppler becomes the velocity measurement, before the registration as in its variant.
  updaters_.erase(std::remove_if(updaters_.begin(), updaters_.end(),
                                 [](const Updater* u) { return u->name() == "learned_velocity"; }),
                  updaters_.end());
  // The learned model set the position without the state's velocity, which may have wandered far while its
  // covariance stayed small: strapdown integrates it from now on, so the Doppler resets it first.
  if (doppler_) doppler_->request_reset();
  if (doppler_standby_) {
    config_.doppler.enabled = true;
    const auto at = std::find(updaters_.begin(), updaters_.end(), static_cast<Updater*>(registration_.get()));
    updaters_.insert(at, doppler_standby_.get());
    owned_.push_back(std::move(doppler_standby_));
  }
}

void OdometryPipeline::record(PoseEstimate& est, const UpdaterResult& r) {
  est.updates.push_back(r);
  if (replaying_) return;
  health_.add(r);
  if (!r.attempted) return;
  if (r.name == "registration") {
    est.matched = r.accepted;
    if (std::isfinite(r.nis)) est.mahalanobis2 = r.nis;
    if (r.reason == "gated" || r.reason == "numerical") ++stats_.gated_updates;
    else if (!r.accepted) ++stats_.matcher_failures;
  } else if (r.accepted && r.name == "doppler") {
    ++stats_.doppler_updates;
  } else if (r.accepted && r.name == "standstill") {
    est.standstill = true;
    ++stats_.standstill_updates;
  } else if (r.accepted && r.name == "learned_velocity") {
    ++stats_.learned_velocity_updates;
  } else if (r.accepted && r.name == "baro") {
    ++stats_.baro_updates;
  }
}

void OdometryPipeline::remember(RadarScan scan, Rewind before) {
  before.scan = std::move(scan);
  history_.push_back(std::move(before));
  // The last window of compared scans (and the uncompared ones among them), but never more than a few windows
  // of scans (standstill is not compared).
  const int window = config_.motion_check.window_scans;
  int compared = 0;
  for (const Rewind& r : history_) compared += r.compared;
  while (!history_.empty() &&
         (compared > window || static_cast<int>(history_.size()) > 4 * window)) {
    compared -= history_.front().compared;
    history_.pop_front();
  }
}

PoseEstimate OdometryPipeline::rewind_and_fall_back(RadarScan scan, Rewind current, const std::string& why,
                                                    bool whole_history) {
  // Back to just before the earliest disagreeing scan of the window that called the mismatch: the model's
  // error entered the state there. A platform that moves unlike the training runs has spoiled every scan
  // remembered: back to the oldest (after the filter's initialisation: the first scan's state has none).
  // At most the last window of scans either way: a live node stalls while the scans run again (80 of them
  // held up the ROS node's next radar message past the one after it on the real bag).
  const std::size_t keep = static_cast<std::size_t>(std::max(config_.motion_check.window_scans, 1));
  const auto first = history_.size() > keep ? history_.end() - static_cast<std::ptrdiff_t>(keep) : history_.begin();
  const auto from = std::find_if(first, history_.end(),
                                 [&](const Rewind& r) { return whole_history ? r.initialised : r.disagreed; });
  const std::size_t start = static_cast<std::size_t>(from - history_.begin());
  const Rewind& to = start < history_.size() ? history_[start] : current;
  ukf_ = to.ukf;
  last_time_ = to.last_time;
  last_stamp_ = to.last_stamp;
  while (!body_velocity_.empty() && body_velocity_.back().first > last_time_) body_velocity_.pop_back();
  char buf[96];
  std::snprintf(buf, sizeof buf, "; the filter went back %zu scans (to t = %.3f s) and ran them again",
                history_.size() - std::min(start, history_.size()), ns_to_seconds(to.last_time));
  health_.fall_back(current.t, why + buf + (doppler_ ? ", its velocity reset from the Doppler" : ""));
  fall_back();
  // The map was built on the poses the model spoiled: it starts again from the rewound state.
  if (registration_) {
    auto fresh = make_registration();
    std::replace(updaters_.begin(), updaters_.end(), static_cast<Updater*>(registration_.get()),
                 static_cast<Updater*>(fresh.get()));
    registration_ = std::move(fresh);
  }
  std::deque<Rewind> again;
  for (std::size_t i = start; i < history_.size(); ++i) again.push_back(std::move(history_[i]));
  history_.clear();
  // The poses of those scans were returned already; the state they leave is what counts. The run's counts and
  // health keep their first pass.
  replaying_ = true;
  for (Rewind& r : again) revised_.push_back(process(std::move(r.scan)));
  replaying_ = false;
  --stats_.scans;  // this scan is counted again below
  if (scan.detections.empty()) --stats_.empty_scans;
  return process(std::move(scan));
}

PoseEstimate OdometryPipeline::process(RadarScan scan) {
  const auto t_start = std::chrono::steady_clock::now();
  if (!replaying_) {
    ++stats_.scans;
    if (scan.detections.empty()) ++stats_.empty_scans;
  }
  Rewind before;
  if (motion_check_) {
    before.ukf = ukf_;
    before.last_time = last_time_;
    before.last_stamp = last_stamp_;
    before.initialised = initialised_;
  }
  doppler_bin_.add(scan);
  ScanContext ctx = context(scan);
  before.t = ctx.t1;
  PoseEstimate est;
  est.stamp = scan.t;
  est.t = ctx.t1;
  est.points = static_cast<int>(scan.detections.size());
  const bool update = initialised_;
  if (!initialised_) {
    initialise(ctx.t1);
  } else {
    propagator_.propagate(ukf_, ctx.t0, ctx.t1, ctx.standstill || ctx.turning_in_place);
    const std::optional<BodyVelocityObservation> predicted =
        motion_check_ ? propagator_.model().velocity_observation() : std::nullopt;
    if (motion_check_ && ctx.imu) {
      if (std::optional<std::string> why = motion_check_->check_inputs(*ctx.imu, ctx.t1))
        return rewind_and_fall_back(std::move(scan), std::move(before), *why, true);
    }
    if (predicted) {
      if (!ctx.ego) ctx.ego = estimate_ego_velocity(scan, doppler_config(), scan.frame);
      const MotionCheckResult m = motion_check_->check(predicted, *ctx.ego, ctx.T_body_radar,
                                                       ctx.imu_now.gyro - ukf_.state().b_g, ctx.standstill);
      record(est, m.result);
      if (m.mismatch) return rewind_and_fall_back(std::move(scan), std::move(before), m.reason);
      before.compared = m.result.attempted;
      before.disagreed = m.result.attempted && !m.result.accepted;
    }
    for (Updater* u : updaters_) record(est, u->update(ukf_, ctx));
    health_.check(ukf_, ctx.t1);
  }
  if (registration_) {
    registration_->finish_scan(scan, ukf_.state().T_map_body(), ctx.T_body_radar, update);
    est.matches = registration_->matches();
    stats_.keyframes = registration_->keyframes();
  }
  last_time_ = ctx.t1;
  last_stamp_ = scan.t;
  // Keep one second of IMU history behind the filter time (the motion models look back to t0), and what a
  // rewind to the oldest remembered scan needs.
  const TimeNs oldest = history_.empty() ? last_time_ : std::min(last_time_, history_.front().last_time);
  propagator_.trim_before(oldest - kNsPerSecond);
  baro_.trim_before(oldest - kNsPerSecond);
  if (config_.gravity.acceleration_window_s > 0.0) {
    body_velocity_.emplace_back(ctx.t1, ukf_.state().q_world_body.conjugate() * ukf_.state().v_world);
    // One entry at least a window older than the oldest time a rewind may return to stays.
    const TimeNs keep = oldest - seconds_to_ns(config_.gravity.acceleration_window_s);
    while (body_velocity_.size() > 2 && body_velocity_[1].first <= keep) body_velocity_.pop_front();
  }
  est.T_world_body = ukf_.state().T_world_body();
  est.covariance = ukf_.covariance().topLeftCorner<6, 6>();
  est.v_world = ukf_.state().v_world;
  est.gyro_bias = ukf_.state().b_g;
  est.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (motion_check_) remember(std::move(scan), std::move(before));
  return est;
}

}  // namespace mrio
