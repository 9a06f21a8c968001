#pragma once
/// Radar ego-velocity from Doppler: static points of one scan satisfy v_r,i = -u_i . v_radar, so their
/// radial velocities give the radar's own velocity by least squares inside RANSAC (moving objects and
/// ghosts are outliers). A strong extra measurement for the filter (REFERENCE.md section 5).

#include <Eigen/Core>
#include <cstdint>
#include <set>

#include "estimator/types.hpp"

namespace mrio {

struct DopplerConfig {
  double min_snr_db = 10.0;           ///< points weaker than this are not used [dB]
  double inlier_threshold_mps = 0.2;  ///< |residual| of an inlier [m/s] (about half the velocity resolution)
  int iterations = 60;                ///< RANSAC draws of 3 points
  int min_inliers = 6;                ///< fewer: no estimate
  double sigma_floor_mps = 0.08;      ///< floor of the per-point residual std while the bin is unknown [m/s]
  /// The chip's Doppler bin (0: learnt from the scans, DopplerBinTracker) [m/s]. Where it is known and
  /// `floor_from_bin` holds, the per-point floor is its quantisation error, a uniform one over a bin: bin / sqrt(12)
  /// (0.082 m/s for the shipped .cfg's 0.285 m/s bins, 0.036 for the real bag's 0.125).
  double bin_mps = 0.0;
  bool floor_from_bin = true;
};

/// The Doppler bin of a stream of scans, learnt as they come: the chip reports whole bins, so the smallest
/// non-zero |Doppler| seen is one bin while every value seen is a whole multiple of it (to 1%). A stream with
/// more than kMaxValues distinct values is not quantised. Feeding a scan twice changes nothing (a rewound
/// filter runs scans again).
class DopplerBinTracker {
 public:
  static constexpr std::size_t kMaxValues = 4096;
  void add(const RadarScan& scan);
  /// The bin [m/s]; NaN before a non-zero Doppler, while some value is no whole multiple of the smallest, or
  /// when the stream is not quantised.
  double bin_mps() const;

 private:
  std::set<double> values_;  // the distinct non-zero |Doppler| values seen
  std::size_t off_ = 0;      // how many of them are no whole multiple of the smallest
  bool given_up_ = false;
};

/// `config` for this scan: its bin_mps the bin known (config.bin_mps, else the tracker's; 0 while unknown), and its
/// floor bin / sqrt(12) where floor_from_bin holds and the bin is known, sigma_floor_mps otherwise.
DopplerConfig with_quantisation_floor(const DopplerConfig& config, const DopplerBinTracker& tracker);

struct EgoVelocityResult {
  bool valid = false;
  Eigen::Vector3d v_radar = Eigen::Vector3d::Zero();         ///< radar velocity in the radar frame [m/s]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< [m^2/s^2]
  int inliers = 0;
  double bin_mps = 0.0;   ///< the Doppler bin the fit knew (0: unknown) [m/s]
  int distinct_bins = 0;  ///< how many different Doppler values its inliers read (with the bin known)
};

/// Estimates the radar's velocity from one scan; the RANSAC draws are seeded by `seed` (deterministic).
EgoVelocityResult estimate_ego_velocity(const RadarScan& scan, const DopplerConfig& config, std::uint64_t seed);

}  // namespace mrio
