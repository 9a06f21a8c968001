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
  /// > 0, with the bin known: the fit reads each inlier's Doppler as the bin it names (the chip rounds the
  /// radial velocity to a whole bin), blurred by this much noise, and takes the maximum-likelihood velocity
  /// (refine_quantised) instead of the least squares, which the rounding biases in a steady motion (a
  /// simulated 0.8 m/s run's forward speed read 7% high through 0.285 m/s bins). 0.03 chosen on the tuning
  /// set over 0.01 and 0.05 (docs/filter.md) [m/s]
  double quantised_sigma_mps = 0.03;
  /// The likelihood a point has whatever its bin, in that fit: a return the rounding does not explain (the
  /// RANSAC's 0.2 m/s threshold spans 3 of the real bag's 0.125 m/s bins) pulls by 1 / sigma^2 without it. At 0
  /// the real bag's milli-rio runs (which fall back to the Doppler) were 17.8 cm mean against ekf_rio, 15.6 at
  /// 0.001 (15.5 with the least squares); the tuning set preferred 0 by 0.23 +- 0.13 cm (docs/filter.md) [-]
  double quantised_outlier = 0.001;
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

/// The maximum-likelihood velocity of points whose radial velocities vr_i = -u_i . v were rounded to whole bins
/// of `bin` and blurred by `sigma`: each point's likelihood is P(vr_i - bin/2 < -u_i . v + noise < vr_i + bin/2),
/// a difference of normal CDFs, log-concave in v. Damped Newton from `v0` (the least squares); returns v0 where
/// no step lowers the negative log-likelihood.
Eigen::Vector3d refine_quantised(const std::vector<Eigen::Vector3d>& u, const std::vector<double>& vr,
                                 const std::vector<int>& idx, double bin, double sigma, const Eigen::Vector3d& v0,
                                 double outlier = 0.0);

/// Estimates the radar's velocity from one scan; the RANSAC draws are seeded by `seed` (deterministic).
EgoVelocityResult estimate_ego_velocity(const RadarScan& scan, const DopplerConfig& config, std::uint64_t seed);

}  // namespace mrio
