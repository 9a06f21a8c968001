#pragma once
/// Statistics of a dataset's radar clouds that tell a real chip from a simulation (docs/simulator.md,
/// "Comparing with a real chip"): density, range and angle spread, SNR above the detection floor, Doppler
/// consistency and the clustering of its outliers, persistence from frame to frame, near-field returns.
/// Defined on the data alone (no ground truth), so a recording and a simulation are measured alike.
/// The code behind `mrio stats`.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/doppler.hpp"

namespace mrio {

struct CloudStatsConfig {
  /// A frame is still when at least `still_min_points` points exist and `still_fraction` of them have
  /// |Doppler| <= `still_doppler_mps`, or when its Doppler ego-velocity fit is valid with a speed of at most
  /// `still_speed_mps` (a still sensor watching a walker); moving when it is not still and the fit is valid
  /// with a speed of at least `moving_min_speed_mps`. Other frames count in neither.
  double still_doppler_mps = 0.05;
  double still_speed_mps = 0.05;
  double still_fraction = 0.9;
  int still_min_points = 8;
  double moving_min_speed_mps = 0.2;
  DopplerConfig doppler{0.0};  ///< the ego-velocity fit (every point used: min_snr_db 0)
  double persistence_radius_m = 0.15;  ///< a point persists when the next frame has one this close
  int off_zero_bins = 2;               ///< still frames: points more than this many Doppler bins off zero
  double outlier_mps = 0.2;            ///< moving frames: |Doppler - ego-velocity fit| above this is an outlier
  double cluster_radius_m = 0.5;       ///< an outlier is clustered with another outlier this close
  double near_range_m = 1.0;           ///< near-field points: range under this
  /// Range pairs: a point whose frame holds another of the same Doppler within this angle, one range step off
  /// (within a quarter step): one return the chip reports in two adjacent range bins (no range peak grouping).
  double pair_angle_deg = 5.0;
  double floor_quantile = 0.005;       ///< the detection floor: this quantile of every point's SNR
  std::uint64_t seed = 1;              ///< the fit's RANSAC draws
};

struct CloudStats {
  std::size_t frames = 0, frames_moving = 0, frames_still = 0, points = 0;
  double points_per_frame_moving = 0, points_per_frame_still = 0;
  double median_range_moving_m = 0;
  double azimuth_sd_moving_deg = 0;  ///< spread of atan2(y, x) in the radar frame
  double elevation_sd_moving_deg = 0;   ///< spread of asin(z / range) in the radar frame
  double doppler_residual_rms_mps = 0;  ///< moving frames: the fit's inliers about it
  double outlier_share_moving = 0;      ///< moving frames: points off the fit by more than outlier_mps
  double outliers_clustered = 0;        ///< of those outliers, the share with another within cluster_radius_m
  double persistence_still = 0, persistence_moving = 0;
  double off_zero_share_still = 0;  ///< NaN: the Doppler bin is unknown
  /// dataset.yaml's radial velocity resolution, else the data's whole-bin step (NaN if not quantised)
  double doppler_bin_mps = 0;
  bool doppler_bin_inferred = false;
  double snr_floor_db = 0, median_snr_above_floor_moving_db = 0, share_within_3db_of_floor_moving = 0;
  double near_share = 0;  ///< every frame's points under near_range_m
  /// dataset.yaml's range resolution, else the data's step (NaN if not quantised)
  double range_step_m = 0;
  bool range_step_inferred = false;
  double range_pair_share = 0;  ///< every frame's points in a range pair (see pair_angle_deg); NaN: no step
};

/// Measures `dataset`'s radar frames (see the fields; NaN where a statistic has no data, e.g. no still frame).
CloudStats compute_cloud_stats(const Dataset& dataset, const CloudStatsConfig& config = {});

/// Statistics of several datasets side by side as a Markdown table (one column each, headed by `names`).
std::string format_cloud_stats(const std::vector<std::string>& names, const std::vector<CloudStats>& stats);

}  // namespace mrio
