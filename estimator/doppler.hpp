#pragma once
/// Radar ego-velocity from Doppler: static points of one scan satisfy v_r,i = -u_i . v_radar, so their
/// radial velocities give the radar's own velocity by least squares inside RANSAC (moving objects and
/// ghosts are outliers). A strong extra measurement for the filter (REFERENCE.md section 5).

#include <Eigen/Core>
#include <cstdint>

#include "estimator/types.hpp"

namespace mrio {

struct DopplerConfig {
  double min_snr_db = 10.0;           ///< points weaker than this are not used [dB]
  double inlier_threshold_mps = 0.2;  ///< |residual| of an inlier [m/s] (about half the velocity resolution)
  int iterations = 60;                ///< RANSAC draws of 3 points
  int min_inliers = 6;                ///< fewer: no estimate
  double sigma_floor_mps = 0.08;      ///< floor of the per-point residual std (Doppler quantisation) [m/s]
};

struct EgoVelocityResult {
  bool valid = false;
  Eigen::Vector3d v_radar = Eigen::Vector3d::Zero();         ///< radar velocity in the radar frame [m/s]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< [m^2/s^2]
  int inliers = 0;
};

/// Estimates the radar's velocity from one scan; the RANSAC draws are seeded by `seed` (deterministic).
EgoVelocityResult estimate_ego_velocity(const RadarScan& scan, const DopplerConfig& config, std::uint64_t seed);

}  // namespace mrio
