#pragma once
/// People walking through a scene, as the radar sees them: each a vertical cylinder standing on the floor that
/// occludes the scene behind it and returns with its own Doppler, torso moving with the walk and legs and arms
/// swinging with the gait (micro-Doppler). Paths are straight legs between random free waypoints of the scene,
/// with pauses, drawn once from a seed; walkers do not avoid each other or the radar.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/raycaster.hpp"
#include "sim/scene.hpp"

namespace mrio::sim {

/// The `walkers` section of a scenario.
struct WalkerConfig {
  int count = 0;               ///< people in the scene
  std::uint64_t seed = 0;      ///< draws their paths (0: from the run's seed)
  double speed_mps = 1.2;      ///< mean walking speed, each walker within +-20% of it [m/s]
  double height_m = 1.75;      ///< body height [m]
  double radius_m = 0.18;      ///< body radius (torso with arms) [m]
  double reflectivity = 0.5;   ///< diffuse backscatter of skin and clothes at normal incidence [m^2/m^2]
  double max_pause_s = 2.0;    ///< a pause at each waypoint, uniform in 0..this [s]
  double stride_m = 1.4;       ///< two steps [m]
  double leg_swing_rad = 0.4;  ///< amplitude of a leg's swing about the hip (arms: 0.6 of it, opposite) [rad]
};

/// One walker at one instant.
struct WalkerPose {
  Eigen::Vector3d feet = Eigen::Vector3d::Zero();      ///< on the floor, world frame [m]
  Eigen::Vector3d heading = Eigen::Vector3d::UnitX();  ///< unit, horizontal
  double speed_mps = 0.0;                              ///< 0 while paused
  double gait_phase_rad = 0.0;                         ///< of the left leg's swing
  double gait_rate_rad_s = 0.0;                        ///< d phase / dt
  double height_m = 1.75, radius_m = 0.18, leg_swing_rad = 0.4;
  double reflectivity = 0.5;  ///< diffuse backscatter of the body [m^2/m^2]

  /// World velocity of the body's surface at world point p: the walk, plus the limbs' swing about the hip
  /// (legs below half the height, each on its own side) and the shoulders (arms, at the body's sides).
  Eigen::Vector3d surface_velocity(const Eigen::Vector3d& p) const;
  /// The first crossing of the ray o + t d (d unit) with the body within (0, max_t): t and the outward normal.
  bool intersect(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float max_t, float* t, Eigen::Vector3f* normal) const;
};

/// The walkers' paths, planned once for a run.
class WalkerPaths {
 public:
  WalkerPaths() = default;
  /// Plans `config.count` paths over `duration_s` in the free floor of `scene`. Throws Error if a walker finds
  /// no free place to stand.
  WalkerPaths(const Scene& scene, const RayCaster& caster, const WalkerConfig& config, double duration_s,
              std::uint64_t seed);

  std::size_t size() const { return walkers_.size(); }
  /// Every walker at time t [s from the start].
  std::vector<WalkerPose> at(double t) const;

 private:
  struct Leg {
    double t0 = 0.0, walk_s = 0.0, pause_s = 0.0;  // starts walking at t0 for walk_s, then stands for pause_s
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    double phase0 = 0.0;  // gait phase at t0
  };
  struct Walker {
    double speed = 0.0;
    std::vector<Leg> legs;
  };
  WalkerConfig config_;
  std::vector<Walker> walkers_;
};

}  // namespace mrio::sim
