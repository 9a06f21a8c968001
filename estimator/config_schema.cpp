#include "estimator/config_schema.hpp"

#include <cmath>
#include <sstream>

#include "estimator/data_files.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/text_io.hpp"

namespace mrio {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The member a key sets, as a reference-returning accessor (the parentheses make decltype(auto) a reference).
#define MRIO_MEMBER(member) [](PipelineConfig& c) -> decltype(auto) { return (c.member); }

struct Range {
  double min = -kInf, max = kInf;
  bool min_open = false;
};
const Range kAny{};
const Range kPositive{0.0, kInf, true};
const Range kNonNegative{0.0, kInf, false};
Range at_least(double v) { return Range{v, kInf, false}; }

template <typename Ref>
ConfigKey number(const char* section, const char* key, const char* unit, Ref ref, Range range, const char* doc) {
  ConfigKey k;
  k.section = section;
  k.key = key;
  k.unit = unit;
  k.doc = doc;
  k.min = range.min;
  k.max = range.max;
  k.min_open = range.min_open;
  using T = std::remove_reference_t<decltype(ref(std::declval<PipelineConfig&>()))>;
  if constexpr (std::is_same_v<T, double>) {
    k.type = ConfigType::kDouble;
    k.ref_double = ref;
    k.get = [ref](const PipelineConfig& c) { return format_double(ref(const_cast<PipelineConfig&>(c))); };
  } else {
    static_assert(std::is_same_v<T, int>);
    k.type = ConfigType::kInt;
    k.ref_int = ref;
    k.get = [ref](const PipelineConfig& c) { return std::to_string(ref(const_cast<PipelineConfig&>(c))); };
  }
  return k;
}

template <typename Ref>
ConfigKey flag(const char* section, const char* key, Ref ref, const char* doc) {
  ConfigKey k;
  k.section = section;
  k.key = key;
  k.type = ConfigType::kBool;
  k.doc = doc;
  k.ref_bool = ref;
  k.get = [ref](const PipelineConfig& c) { return ref(const_cast<PipelineConfig&>(c)) ? "true" : "false"; };
  return k;
}

/// A key naming one of a few values of the member's type.
template <typename Ref, typename T = std::remove_reference_t<decltype(std::declval<Ref>()(std::declval<PipelineConfig&>()))>>
ConfigKey choice(const char* section, const char* key, Ref ref, std::vector<std::pair<std::string, T>> values,
                 const char* doc) {
  ConfigKey k;
  k.section = section;
  k.key = key;
  k.type = ConfigType::kChoice;
  k.doc = doc;
  for (const auto& v : values) k.choices.push_back(v.first);
  k.get = [ref, values](const PipelineConfig& c) {
    const T& cur = ref(const_cast<PipelineConfig&>(c));
    for (const auto& [name, v] : values)
      if (v == cur) return name;
    return std::string("?");
  };
  k.set_choice = [ref, values](PipelineConfig& c, std::size_t i) { ref(c) = values[i].second; };
  return k;
}

std::vector<ConfigKey> build_schema() {
  std::vector<ConfigKey> s;
  const auto add = [&](ConfigKey k) { s.push_back(std::move(k)); };
  // pipeline: which parts run
  add(flag("pipeline", "use_association", MRIO_MEMBER(registration.use_association),
           "register the associated points (false: all points, the no-association ablation)"));
  add(flag("pipeline", "use_matcher", MRIO_MEMBER(registration.enabled),
           "registration against the map (false: the IMU-only ablation)"));
  add(flag("pipeline", "use_doppler", MRIO_MEMBER(doppler.enabled), "the Doppler ego-velocity update"));
  add(flag("pipeline", "use_gravity", MRIO_MEMBER(gravity.enabled), "the gravity (accelerometer) update"));
  add(flag("pipeline", "use_baro", MRIO_MEMBER(baro.enabled),
           "the barometer's height update, when the data has a barometer (its bias joins the state)"));
  add(flag("pipeline", "use_floor", MRIO_MEMBER(floor.enabled),
           "the floor's returns as a height measurement (the floor's height joins the state)"));
  add(flag("pipeline", "imu_velocity", MRIO_MEMBER(imu_velocity),
           "velocity from the accelerometer between scans (false: held constant, the paper's)"));
  add(flag("pipeline", "learned_velocity", MRIO_MEMBER(learned_velocity.enabled),
           "the learned model's lateral/vertical velocity as a measurement"));
  add(number("pipeline", "learned_velocity_sigma_mps", "m/s", MRIO_MEMBER(learned_velocity.sigma_mps), kPositive,
             "noise of that measurement"));
  add(number("pipeline", "gravity_sigma_mps2", "m/s^2", MRIO_MEMBER(gravity.sigma_mps2), kPositive,
             "unmodelled acceleration in the gravity update"));
  add(number("pipeline", "gravity_gate_chi2", "", MRIO_MEMBER(gravity.gate_chi2), kPositive,
             "chi^2 gate of the gravity update (3 dof)"));
  add(number("pipeline", "gravity_acceleration_window_s", "s", MRIO_MEMBER(gravity.acceleration_window_s),
             kNonNegative,
             "the platform's acceleration in the gravity update from the filter's velocities this far apart (0: "
             "unmodelled)"));
  add(flag("pipeline", "gravity_compensate_acceleration", MRIO_MEMBER(gravity.compensate_acceleration),
           "subtract that acceleration (false: only widen the noise by it)"));
  add(flag("pipeline", "gravity_compensate_riding", MRIO_MEMBER(gravity.compensate_riding),
           "subtract it where the motion model rides on its floor (a ground platform), whatever the above says"));
  add(number("pipeline", "gravity_acceleration_share", "", MRIO_MEMBER(gravity.acceleration_share), kNonNegative,
             "the gravity noise widens by this share of that acceleration's size"));
  add(flag("pipeline", "map_all_points", MRIO_MEMBER(registration.map_all_points),
           "map every valid point (false: only the associated ones)"));
  add(choice("pipeline", "motion_model", MRIO_MEMBER(motion_model),
             std::vector<std::pair<std::string, std::string>>{{"constant-velocity", "constant-velocity"},
                                                              {"imu-integration", "imu-integration"},
                                                              {"lstm", "lstm"}},
             "the position step between scans"));
  {
    ConfigKey k;
    k.section = "pipeline";
    k.key = "motion_model_file";
    k.type = ConfigType::kString;
    k.doc = "the learned model's file (empty: the shipped models/motion_lstm.mrio)";
    k.ref_string = MRIO_MEMBER(motion_model_file);
    k.get = [](const PipelineConfig& c) {
      // The shipped model where it is found; empty (which means it) where it is not, so that printing the
      // configuration never needs the data folder.
      return c.motion_model_file.empty() ? find_shipped_file(kShippedMotionModel).value_or("")
                                         : c.motion_model_file;
    };
    add(k);
  }
  add(number("pipeline", "motion_model_velocity_clamp_sigma", "", MRIO_MEMBER(motion_model_velocity_clamp_sigma),
             kPositive,
             "the learned model reads the body velocity within this many sigma of its training runs' and moves at "
             "constant velocity beyond"));
  // state: the optional blocks
  add(flag("state", "accel_bias", MRIO_MEMBER(state.accel_bias), "estimate the accelerometer bias"));
  add(number("state", "initial_accel_bias_sigma_mps2", "m/s^2", MRIO_MEMBER(state.initial_accel_bias_sigma_mps2),
             kPositive, "its initial sigma (it starts at 0)"));
  add(number("state", "accel_bias_random_walk", "m/s^3/sqrt(Hz)", MRIO_MEMBER(state.accel_bias_random_walk),
             kNonNegative, "its random walk (dataset.yaml's accelerometer_random_walk when it has one)"));
  add(flag("state", "time_offset", MRIO_MEMBER(state.time_offset), "estimate the radar-IMU time offset online"));
  add(number("state", "initial_time_offset_s", "s", MRIO_MEMBER(state.initial_time_offset_s), Range{-1.0, 1.0},
             "radar stamp minus IMU time: the start (or the fixed value when not estimated; mrio run --calibration)"));
  add(number("state", "initial_time_offset_sigma_s", "s", MRIO_MEMBER(state.initial_time_offset_sigma_s), kPositive,
             "its initial sigma"));
  add(number("state", "time_offset_random_walk", "s/sqrt(s)", MRIO_MEMBER(state.time_offset_random_walk),
             kNonNegative, "its random walk"));
  add(flag("state", "extrinsic", MRIO_MEMBER(state.extrinsic),
           "estimate T_body_radar online (it starts at the rig's, or mrio run --calibration's)"));
  add(number("state", "initial_extrinsic_rotation_sigma_rad", "rad",
             MRIO_MEMBER(state.initial_extrinsic_rotation_sigma_rad), kPositive, "its rotation's initial sigma"));
  add(number("state", "initial_extrinsic_translation_sigma_m", "m",
             MRIO_MEMBER(state.initial_extrinsic_translation_sigma_m), kPositive, "its translation's initial sigma"));
  add(number("state", "extrinsic_rotation_random_walk", "rad/sqrt(s)",
             MRIO_MEMBER(state.extrinsic_rotation_random_walk), kNonNegative, "its rotation's random walk"));
  add(number("state", "extrinsic_translation_random_walk", "m/sqrt(s)",
             MRIO_MEMBER(state.extrinsic_translation_random_walk), kNonNegative, "its translation's random walk"));
  add(flag("state", "registration_corrects_calibration", MRIO_MEMBER(registration.corrects_calibration),
           "the registration corrects the time offset and extrinsic too (false: it only considers them, a Schmidt "
           "update; its map, built with their own values, reads them back)"));
  add(number("state", "initial_baro_bias_sigma_m", "m", MRIO_MEMBER(state.initial_baro_bias_sigma_m), kPositive,
             "the barometer bias' initial sigma (it starts at 0: the reference pressure is the start's height)"));
  add(number("state", "baro_bias_random_walk", "m/sqrt(s)", MRIO_MEMBER(state.baro_bias_random_walk), kNonNegative,
             "its random walk (the room's pressure moving with weather and ventilation)"));
  add(flag("state", "map_height", MRIO_MEMBER(state.map_height),
           "estimate the registration map's height against the world's (the array's elevation bias climbs it)"));
  add(number("state", "initial_map_height_sigma_m", "m", MRIO_MEMBER(state.initial_map_height_sigma_m), kPositive,
             "the map height's initial sigma"));
  add(number("state", "map_height_random_walk", "m/sqrt(m)", MRIO_MEMBER(state.map_height_random_walk), kNonNegative,
             "the map height's random walk per metre travelled horizontally"));
  add(flag("state", "map_climb", MRIO_MEMBER(state.map_climb),
           "with the map height: estimate its steady climb per metre moved along the radar's boresight"));
  add(number("state", "initial_map_climb_sigma", "m/m", MRIO_MEMBER(state.initial_map_climb_sigma), kPositive,
             "the climb's initial sigma"));
  add(number("state", "map_climb_random_walk", "(m/m)/sqrt(m)", MRIO_MEMBER(state.map_climb_random_walk),
             kNonNegative, "the climb's random walk per metre travelled horizontally"));
  add(number("state", "floor_height_random_walk", "m/sqrt(m)", MRIO_MEMBER(state.floor_height_random_walk),
             kNonNegative, "with the floor update: the floor height's random walk per metre travelled horizontally"));
  add(flag("state", "floor_follows_slope", MRIO_MEMBER(state.floor_follows_slope),
           "with the floor update and the learned model: the floor's height follows the slope the body's attitude "
           "says it rides on (its up axis at the start is the level floor's normal)"));
  add(flag("state", "ride_on_floor", MRIO_MEMBER(state.ride_on_floor),
           "with the floor located and the learned model: the body's height moves with the floor's (its slope "
           "followed, its walk), not by the velocity's vertical"));
  add(number("state", "floor_slope_from", "m/m", MRIO_MEMBER(state.floor_slope_from), kNonNegative,
             "a slope under this is read as the attitude's error: the floor is held level"));
  add(number("state", "floor_slope_blend", "m/m", MRIO_MEMBER(state.floor_slope_blend), kPositive,
             "above floor_slope_from, the share of the slope followed rises smoothly to all of it over this"));
  // baro
  add(number("baro", "sigma_m", "m", MRIO_MEMBER(baro.sigma_m), kPositive,
             "white noise of one barometer sample, as height"));
  add(number("baro", "gate_chi2", "", MRIO_MEMBER(baro.gate_chi2), kPositive, "chi^2 gate (1 dof)"));
  add(number("baro", "reference_samples", "", MRIO_MEMBER(baro.reference_samples), at_least(1),
             "the first samples, averaged into the reference pressure"));
  // floor
  add(number("floor", "band_m", "m", MRIO_MEMBER(floor.band_m), kPositive,
             "a return within this of the floor's height is read as the floor"));
  add(number("floor", "min_below_radar_m", "m", MRIO_MEMBER(floor.min_below_radar_m), kNonNegative,
             "and lies at least this far below the radar"));
  add(number("floor", "max_range_m", "m", MRIO_MEMBER(floor.max_range_m), kPositive, "and nearer than this"));
  add(number("floor", "min_points", "", MRIO_MEMBER(floor.min_points), at_least(1),
             "fewer floor returns in a scan: no measurement"));
  add(number("floor", "elevation_sigma_rad", "rad", MRIO_MEMBER(floor.elevation_sigma_rad), kNonNegative,
             "a return's height error per metre of range"));
  add(number("floor", "point_sigma_m", "m", MRIO_MEMBER(floor.point_sigma_m), kPositive,
             "a return's height error at zero range"));
  add(number("floor", "scene_sigma_m", "m", MRIO_MEMBER(floor.scene_sigma_m), kPositive,
             "how far the floor returns' mean sits off the floor, varying along the path (wall feet, low objects)"));
  add(number("floor", "gate_chi2", "", MRIO_MEMBER(floor.gate_chi2), kPositive, "chi^2 gate (1 dof)"));
  add(number("floor", "init_points", "", MRIO_MEMBER(floor.init_points), at_least(1),
             "returns below the radar gathered before the floor is located (their densest band)"));
  add(number("floor", "min_peak_ratio", "", MRIO_MEMBER(floor.min_peak_ratio), kNonNegative,
             "the floor's band holds this many times the returns of the two band widths above it, or is no floor"));
  // doppler
  add(number("doppler", "min_snr_db", "dB", MRIO_MEMBER(doppler.ego.min_snr_db), kAny,
             "points weaker than this are not used"));
  add(number("doppler", "inlier_threshold_mps", "m/s", MRIO_MEMBER(doppler.ego.inlier_threshold_mps), kPositive,
             "RANSAC inlier band of a radial velocity"));
  add(number("doppler", "iterations", "", MRIO_MEMBER(doppler.ego.iterations), at_least(1), "RANSAC draws"));
  add(number("doppler", "min_inliers", "", MRIO_MEMBER(doppler.ego.min_inliers), at_least(3),
             "fewer inliers: no estimate"));
  add(number("doppler", "sigma_floor_mps", "m/s", MRIO_MEMBER(doppler.ego.sigma_floor_mps), kPositive,
             "floor of the per-point residual sigma while the Doppler bin is unknown (or floor_from_bin is off)"));
  add(number("doppler", "bin_mps", "m/s", MRIO_MEMBER(doppler.ego.bin_mps), kNonNegative,
             "the chip's Doppler bin (dataset.yaml's radial velocity resolution); 0: learnt from the scans (the "
             "smallest non-zero |Doppler| while every one is a whole multiple of it)"));
  add(flag("doppler", "floor_from_bin", MRIO_MEMBER(doppler.ego.floor_from_bin),
           "where the bin is known, the per-point floor is its quantisation error, bin / sqrt(12)"));
  add(number("doppler", "quantised_sigma_mps", "m/s", MRIO_MEMBER(doppler.ego.quantised_sigma_mps), kNonNegative,
             "> 0 with the bin known: the fit reads each Doppler as its whole bin blurred by this noise (maximum "
             "likelihood; 0: least squares)"));
  add(number("doppler", "quantised_outlier", "", MRIO_MEMBER(doppler.ego.quantised_outlier), Range{0.0, 1.0},
             "in that fit, the likelihood a point has whatever its bin (a return the rounding does not explain)"));
  add(number("doppler", "covariance_scale", "", MRIO_MEMBER(doppler.covariance_scale), kPositive,
             "inflation of the least-squares covariance"));
  add(flag("doppler", "shared_quantisation", MRIO_MEMBER(doppler.shared_quantisation),
           "add bin^2 / 12 over the number of distinct bins the fit's inliers read to every axis of its covariance "
           "(the rounding the points of a steady motion share)"));
  add(number("doppler", "vertical_scale", "", MRIO_MEMBER(doppler.vertical_scale), kNonNegative,
             "> 0: use the vertical component with its variance times this; 0: drop it"));
  add(number("doppler", "gate_chi2", "", MRIO_MEMBER(doppler.gate_chi2), kPositive,
             "chi^2 gate (2 dof; 2.45 more with the vertical)"));
  add(number("doppler", "reset_after_gated", "", MRIO_MEMBER(doppler.reset_after_gated), at_least(0),
             "this many gate refusals in a row: forget the velocity and take the next strong fit (0: never)"));
  add(number("doppler", "reset_sigma_mps", "m/s", MRIO_MEMBER(doppler.reset_sigma_mps), kPositive,
             "the forgotten velocity's sigma"));
  add(number("doppler", "model_velocity_clamp_sigma", "", MRIO_MEMBER(doppler.model_velocity_clamp_sigma), kPositive,
             "with the Doppler update, the learned model reads the body velocity within this many sigma of its "
             "training runs' (pipeline.motion_model_velocity_clamp_sigma otherwise)"));
  add(number("doppler", "reset_min_inliers", "", MRIO_MEMBER(doppler.reset_min_inliers), at_least(3),
             "a reset takes only a fit of at least this many inliers"));
  // motion_check
  add(flag("motion_check", "enabled", MRIO_MEMBER(motion_check.enabled),
           "check the learned model's velocity against the Doppler's; strapdown and the Doppler when it does not fit"));
  add(number("motion_check", "window_scans", "", MRIO_MEMBER(motion_check.window_scans), at_least(1),
             "the last scans (moving, both velocities known) the decision looks at"));
  add(number("motion_check", "scan_quantile", "", MRIO_MEMBER(motion_check.scan_quantile), Range{0.5, 0.9999},
             "a scan disagrees when its NIS exceeds this chi^2 quantile"));
  add(number("motion_check", "mismatch_fraction", "", MRIO_MEMBER(motion_check.mismatch_fraction),
             Range{0.0, 1.0, true}, "share of the window that must disagree to give up on the model"));
  add(number("motion_check", "tolerance_mps", "m/s", MRIO_MEMBER(motion_check.tolerance_mps), kPositive,
             "the model's velocity error allowed for"));
  add(number("motion_check", "min_inliers", "", MRIO_MEMBER(motion_check.min_inliers), at_least(3),
             "Doppler fits from fewer inliers are not compared"));
  add(number("motion_check", "max_sway_ratio", "", MRIO_MEMBER(motion_check.max_sway_ratio), kNonNegative,
             "fall back when the roll and pitch rates' RMS exceeds this many times the training data's (0: off)"));
  add(number("motion_check", "sway_window_s", "s", MRIO_MEMBER(motion_check.sway_window_s), kPositive,
             "the window of that RMS"));
  // standstill
  add(flag("standstill", "enabled", MRIO_MEMBER(standstill.enabled), "the standstill detector and its updates"));
  add(number("standstill", "max_doppler_mps", "m/s", MRIO_MEMBER(standstill.max_doppler_mps), kNonNegative,
             "|Doppler| of a point at standstill"));
  add(number("standstill", "min_fraction", "", MRIO_MEMBER(standstill.min_fraction), Range{0.0, 1.0, true},
             "share of the strong points that must show it"));
  add(number("standstill", "min_points", "", MRIO_MEMBER(standstill.min_points), at_least(1),
             "fewer strong points: no decision"));
  add(number("standstill", "min_snr_db", "dB", MRIO_MEMBER(standstill.min_snr_db), kAny, "a strong point's SNR"));
  add(number("standstill", "max_horizontal_accel_mps2", "m/s^2", MRIO_MEMBER(standstill.max_horizontal_accel_mps2),
             kNonNegative, "the accelerometer's mean horizontal acceleration must stay under this"));
  add(number("standstill", "max_yaw_rate_radps", "rad/s", MRIO_MEMBER(standstill.max_yaw_rate_radps), kNonNegative,
             "and the gyro's yaw rate under this"));
  add(number("standstill", "velocity_sigma_mps", "m/s", MRIO_MEMBER(standstill.velocity_sigma_mps), kPositive,
             "noise of the zero-velocity update"));
  add(number("standstill", "yaw_rate_sigma_radps", "rad/s", MRIO_MEMBER(standstill.yaw_rate_sigma_radps),
             kNonNegative, "true yaw rate at standstill, on top of the gyro's white noise"));
  add(number("standstill", "gate_chi2", "", MRIO_MEMBER(standstill.gate_chi2), kPositive,
             "chi^2 gate of each standstill update"));
  add(flag("standstill", "turn_in_place", MRIO_MEMBER(standstill.turn_in_place),
           "zero Doppler while the gyro turns faster: a turn in place (position held, zero velocity)"));
  // association
  add(number("association", "max_value_m2", "m^2", MRIO_MEMBER(association.max_value_m2), kNonNegative,
             "MaxValue: pairs farther apart (squared) are rejected"));
  add(flag("association", "forward_only", MRIO_MEMBER(association.forward_only),
           "reject pairs whose longitudinal change has the wrong sign for forward motion"));
  add(number("association", "forward_margin_m", "m", MRIO_MEMBER(association.forward_margin_m), kNonNegative,
             "tolerance of that sign test"));
  add(number("association", "max_lateral_m2", "m^2", MRIO_MEMBER(association.max_lateral_m2), kPositive,
             "MaxLateral: pairs with a larger squared lateral change are rejected"));
  add(number("association", "min_intensity_db", "dB", MRIO_MEMBER(association.min_intensity_db), kAny,
             "MinIntensity: weaker points are rejected (and not mapped)"));
  add(number("association", "d_tau", "", MRIO_MEMBER(association.d_tau), Range{0.0, 1.0},
             "assigned pairs with a score 1 / (1 + d^2) above this are kept"));
  add(flag("association", "use_predicted_motion", MRIO_MEMBER(association.use_predicted_motion),
           "gate on the previous scan moved by the predicted motion"));
  add(number("association", "fallback_min_points", "", MRIO_MEMBER(registration.fallback_min_points), at_least(0),
             "fewer associated points: the fallback, a wider gate or all points (0: never)"));
  add(number("association", "fallback_min_spread_m", "m", MRIO_MEMBER(registration.fallback_min_spread_m),
             kNonNegative,
             "smaller horizontal spread of the associated points below this: the fallback (0: never)"));
  add(number("association", "fallback_gate_scale", "", MRIO_MEMBER(registration.fallback_gate_scale), kPositive,
             "the fallback first associates again with distance gates this many times wider (1: all points at "
             "once)"));
  // matcher
  add(choice("matcher", "type", MRIO_MEMBER(matcher.type),
             std::vector<std::pair<std::string, MatcherType>>{{"ndt", MatcherType::kNdt}, {"icp", MatcherType::kIcp}},
             "scan-to-map matcher"));
  add(number("matcher", "ndt_resolution_m", "m", MRIO_MEMBER(matcher.ndt_resolution_m), kPositive, "NDT voxel size"));
  add(number("matcher", "ndt_step_size_m", "m", MRIO_MEMBER(matcher.ndt_step_size_m), kPositive,
             "More-Thuente line search step"));
  add(number("matcher", "ndt_min_points_per_cell", "", MRIO_MEMBER(matcher.ndt_min_points_per_cell), at_least(3),
             "map points a voxel needs for a Gaussian (a covariance needs 3)"));
  add(number("matcher", "transformation_epsilon", "", MRIO_MEMBER(matcher.transformation_epsilon), kPositive,
             "convergence threshold"));
  add(number("matcher", "max_iterations", "", MRIO_MEMBER(matcher.max_iterations), at_least(1), "iteration limit"));
  add(number("matcher", "icp_max_correspondence_m", "m", MRIO_MEMBER(matcher.icp_max_correspondence_m), kPositive,
             "ICP correspondence gate"));
  add(number("matcher", "min_points", "", MRIO_MEMBER(matcher.min_points), at_least(1),
             "fewer source points: no match attempted"));
  add(number("matcher", "keyframe_distance_m", "m", MRIO_MEMBER(matcher.keyframe_distance_m), kNonNegative,
             "new keyframe after this much travel"));
  add(number("matcher", "keyframe_angle_deg", "deg", MRIO_MEMBER(matcher.keyframe_angle_deg), kNonNegative,
             "or this much rotation"));
  add(number("matcher", "keyframe_interval_s", "s", MRIO_MEMBER(matcher.keyframe_interval_s), kNonNegative,
             "or this much time"));
  add(number("matcher", "max_keyframes", "", MRIO_MEMBER(matcher.max_keyframes), at_least(1),
             "local window of the map"));
  add(number("matcher", "revisit_radius_m", "m", MRIO_MEMBER(matcher.revisit_radius_m), kNonNegative,
             "archived keyframes laid within this of the position join the map again (0: off)"));
  add(number("matcher", "max_revisit_keyframes", "", MRIO_MEMBER(matcher.max_revisit_keyframes), at_least(0),
             "at most this many archived keyframes in the map, nearest first"));
  add(number("matcher", "max_archived_keyframes", "", MRIO_MEMBER(matcher.max_archived_keyframes), at_least(0),
             "the archive's bound (the oldest go first)"));
  add(number("matcher", "map_voxel_m", "m", MRIO_MEMBER(matcher.map_voxel_m), kPositive, "map downsampling"));
  add(number("matcher", "min_point_sigma_m", "m", MRIO_MEMBER(matcher.min_point_sigma_m), kPositive,
             "floor of the per-point residual sigma in the covariance"));
  add(choice("matcher", "covariance", MRIO_MEMBER(matcher.covariance),
             std::vector<std::pair<std::string, MatcherCovariance>>{{"distribution", MatcherCovariance::kDistribution},
                                                                    {"point", MatcherCovariance::kPointToPoint}},
             "how the match's covariance is computed"));
  add(number("matcher", "covariance_neighbours", "", MRIO_MEMBER(matcher.covariance_neighbours), at_least(1),
             "map points (nearest first) describing the local distribution"));
  add(number("matcher", "covariance_radius_m", "m", MRIO_MEMBER(matcher.covariance_radius_m), kPositive,
             "within this radius of a point"));
  add(number("matcher", "point_range_sigma_m", "m", MRIO_MEMBER(matcher.point_noise.range_sigma_m), kPositive,
             "a detection's range noise"));
  add(number("matcher", "point_azimuth_sigma_deg", "deg", MRIO_MEMBER(matcher.point_noise.azimuth_sigma_deg),
             kPositive, "its azimuth noise"));
  add(number("matcher", "point_elevation_sigma_deg", "deg", MRIO_MEMBER(matcher.point_noise.elevation_sigma_deg),
             kPositive, "its elevation noise"));
  // noise
  add(number("noise", "gyro_noise_density", "rad/s/sqrt(Hz)", MRIO_MEMBER(noise.gyro_noise_density), kNonNegative,
             "gyro white noise (dataset.yaml's when it has one)"));
  add(number("noise", "gyro_bias_random_walk", "rad/s^2/sqrt(Hz)", MRIO_MEMBER(noise.gyro_bias_random_walk),
             kNonNegative, "gyro bias random walk (dataset.yaml's when it has one)"));
  add(number("noise", "acceleration_density", "m/s^2/sqrt(Hz)", MRIO_MEMBER(noise.acceleration_density),
             kNonNegative, "velocity held constant: unmodelled acceleration"));
  add(number("noise", "imu_velocity_density", "m/s^2/sqrt(Hz)", MRIO_MEMBER(noise.imu_velocity_density),
             kNonNegative, "velocity from the accelerometer: its noise and tilt"));
  add(number("noise", "position_density", "m/sqrt(s)", MRIO_MEMBER(noise.position_density), kNonNegative,
             "motion-model position error"));
  add(number("noise", "initial_position_sigma", "m", MRIO_MEMBER(noise.initial_position_sigma), kNonNegative, ""));
  add(number("noise", "initial_rotation_sigma", "rad", MRIO_MEMBER(noise.initial_rotation_sigma), kNonNegative,
             "roll and pitch"));
  add(number("noise", "initial_yaw_sigma", "rad", MRIO_MEMBER(noise.initial_yaw_sigma), kNonNegative,
             "the first pose defines the heading"));
  add(number("noise", "initial_velocity_sigma", "m/s", MRIO_MEMBER(noise.initial_velocity_sigma), kNonNegative, ""));
  add(number("noise", "initial_gyro_bias_sigma", "rad/s", MRIO_MEMBER(noise.initial_gyro_bias_sigma), kNonNegative,
             ""));
  add(number("noise", "measurement_position_floor", "m", MRIO_MEMBER(registration.position_floor_m), kNonNegative,
             "floor of the registration's position sigma"));
  add(number("noise", "measurement_vertical_floor", "m", MRIO_MEMBER(registration.vertical_floor_m), kNonNegative,
             "floor of its world-vertical position sigma"));
  add(number("noise", "measurement_rotation_floor", "rad", MRIO_MEMBER(registration.rotation_floor_rad),
             kNonNegative, "floor of its rotation sigma"));
  // ukf
  add(number("ukf", "alpha", "", MRIO_MEMBER(ukf.alpha), kPositive, "spread of the sigma points"));
  add(number("ukf", "beta", "", MRIO_MEMBER(ukf.beta), kAny, "prior knowledge of the distribution (2: Gaussian)"));
  add(number("ukf", "kappa", "", MRIO_MEMBER(ukf.kappa), kAny, "secondary scaling"));
  add(number("ukf", "gate_chi2", "", MRIO_MEMBER(ukf.gate_chi2), kPositive, "chi^2 gate of the registration (6 dof)"));
  // health
  add(number("health", "max_position_sigma_m", "m", MRIO_MEMBER(health.max_position_sigma_m), kPositive,
             "a position sigma above this flags the run as diverged"));
  add(number("health", "max_refused_in_a_row", "", MRIO_MEMBER(health.max_refused_in_a_row), at_least(1),
             "so do this many gated updates in a row of one updater"));
  return s;
}

#undef MRIO_MEMBER

}  // namespace

std::string ConfigKey::range_text() const {
  const auto num = [](double v) { return format_double(v); };
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi) return "must be in " + std::string(min_open ? "(" : "[") + num(min) + ", " + num(max) + "]";
  if (lo) return std::string("must be ") + (min_open ? "> " : ">= ") + num(min);
  if (hi) return "must be <= " + num(max);
  return "";
}

const std::vector<ConfigKey>& pipeline_config_schema() {
  static const std::vector<ConfigKey> schema = build_schema();
  return schema;
}

std::vector<std::string> pipeline_config_sections() {
  std::vector<std::string> out;
  for (const auto& k : pipeline_config_schema())
    if (out.empty() || out.back() != k.section) out.push_back(k.section);
  return out;
}

std::string pipeline_config_markdown() {
  const PipelineConfig defaults;
  std::ostringstream o;
  o << "# Pipeline configuration\n\n"
    << "Generated from `estimator/config_schema.cpp` by `mrio config --markdown`; do not edit by hand (a test\n"
    << "compares this page with the schema). `mrio run --config FILE` reads these keys (every key optional,\n"
    << "unknown keys rejected with `file:line`), every run writes the resolved values to\n"
    << "`<variant>/config.yaml`, and a sweep names a parameter by its `section.key`.\n";
  std::string section;
  for (const auto& k : pipeline_config_schema()) {
    if (k.section != section) {
      section = k.section;
      o << "\n## " << section << "\n\n| key | type | unit | range | default | what |\n|---|---|---|---|---|---|\n";
    }
    std::string type = k.type == ConfigType::kBool     ? "bool"
                       : k.type == ConfigType::kInt    ? "int"
                       : k.type == ConfigType::kDouble ? "number"
                       : k.type == ConfigType::kString ? "string"
                                                       : "one of";
    std::string range = k.range_text();
    if (k.type == ConfigType::kChoice) {
      range.clear();
      for (const auto& c : k.choices) range += (range.empty() ? "" : ", ") + c;
    }
    std::string def = k.key == "motion_model_file" ? "(shipped model)" : k.get(defaults);
    o << "| `" << k.key << "` | " << type << " | " << k.unit << " | " << range << " | " << def << " | " << k.doc
      << " |\n";
  }
  return o.str();
}

}  // namespace mrio
