#pragma once
/// The filter state as a composite manifold of named blocks (OpenVINS' shape): position, attitude, velocity,
/// gyro bias, and the blocks a configuration switches on: accelerometer bias, radar-IMU time offset, radar
/// extrinsic (rotation and translation of T_body_radar), barometer bias, map height and climb, floor height. A
/// StateLayout says which blocks are active and where each sits in the tangent vector; boxplus/boxminus and the
/// manifold mean work on the active blocks only. Tangent convention: position, velocity, biases (the barometer's too),
/// time offset and extrinsic translation additive; attitude q_world_body * exp(dtheta) (body-frame perturbation);
/// extrinsic rotation q_body_radar * exp(dphi) (radar-frame perturbation).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string_view>
#include <vector>

namespace mrio {

/// The blocks a state can have, in tangent order.
enum class StateBlock : int {
  kPosition,              ///< p_world [m]
  kAttitude,              ///< q_world_body [rad in the tangent]
  kVelocity,              ///< v_world [m/s]
  kGyroBias,              ///< b_g, body frame [rad/s]
  kAccelBias,             ///< b_a, body frame [m/s^2]
  kTimeOffset,            ///< radar stamp minus IMU time [s]
  kExtrinsicRotation,     ///< rotation of T_body_radar [rad in the tangent]
  kExtrinsicTranslation,  ///< translation of T_body_radar [m]
  kBaroBias,              ///< barometric height minus the world height [m]
  kMapHeight,             ///< the registration map's height minus the world's [m]
  kMapClimb,              ///< how fast the map height grows per metre moved along the radar's boresight [m/m]
  kFloorHeight,           ///< the world height of the floor the radar sees [m]
};
constexpr int kStateBlocks = 12;
constexpr int kMaxStateDim = 26;  ///< every block active

/// Tangent size of a block (3, or 1 for the time offset, the barometer bias, the map height and climb, the floor).
int block_size(StateBlock b);
/// Lower-case name ("position", "attitude", "velocity", "gyro_bias", "accel_bias", "time_offset",
/// "extrinsic_rotation", "extrinsic_translation", "baro_bias", "map_height", "map_climb",
/// "floor_height").
std::string_view block_name(StateBlock b);

/// Tangent vectors and covariances: dynamic size up to kMaxStateDim, no heap allocation.
using StateVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateDim, 1>;
using StateCov = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxStateDim, kMaxStateDim>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Which blocks are active and where each sits in the tangent vector. Position, attitude, velocity and gyro
/// bias are always active (the paper's state); the default layout is exactly those (12-D).
class StateLayout {
 public:
  StateLayout() : StateLayout(false, false, false) {}
  StateLayout(bool accel_bias, bool time_offset, bool extrinsic, bool baro_bias = false, bool map_height = false,
              bool map_climb = false, bool floor_height = false);
  bool has(StateBlock b) const { return offset_[static_cast<std::size_t>(b)] >= 0; }
  /// Offset of an active block in the tangent vector (-1 when inactive).
  int offset(StateBlock b) const { return offset_[static_cast<std::size_t>(b)]; }
  int dim() const { return dim_; }
  /// The active blocks, in tangent order.
  std::vector<StateBlock> blocks() const;
  bool operator==(const StateLayout&) const = default;

 private:
  std::array<int, kStateBlocks> offset_{};
  int dim_ = 0;
};

/// The filter state. Inactive blocks keep their values (zero biases and offset, the configured extrinsic).
struct NavState {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();                 ///< [m]
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();  ///< body -> world
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();                 ///< [m/s]
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();                     ///< gyro bias, body frame [rad/s]
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();                     ///< accelerometer bias, body frame [m/s^2]
  double time_offset_s = 0.0;                                        ///< radar stamp minus IMU time [s]
  Eigen::Quaterniond q_body_radar = Eigen::Quaterniond::Identity();  ///< radar -> body
  Eigen::Vector3d p_body_radar = Eigen::Vector3d::Zero();            ///< radar origin in the body frame [m]
  double baro_bias_m = 0.0;   ///< barometric height (from the reference pressure) minus p_world.z() [m]
  double map_height_m = 0.0;  ///< the height of the registration's map frame minus the world's [m]
  /// d map_height / d s, s the distance moved along the radar's horizontal boresight, signed by the radar's up
  /// axis (an elevation bias of the array climbs the map at this rate) [m/m]
  double map_climb = 0.0;
  /// The world height of the floor under the radar (the floor updater's reference; it starts unknown and is
  /// set from the first scans that see the floor) [m]
  double floor_height_m = 0.0;

  Eigen::Isometry3d T_world_body() const;
  /// The body in the registration map's frame: T_world_body raised by map_height_m.
  Eigen::Isometry3d T_map_body() const;
  Eigen::Isometry3d T_body_radar() const;
};

/// A tangent vector with every component of each active block set to that block's entry of `values`
/// (given in StateBlock order; the inactive blocks' entries are ignored).
StateVec per_block(const StateLayout& layout, const std::array<double, kStateBlocks>& values);

/// x [+] d on the active blocks of `layout` (d has layout.dim() entries).
NavState boxplus(const NavState& x, const StateVec& d, const StateLayout& layout = {});
/// a [-] b: the d with b [+] d = a on the active blocks.
StateVec boxminus(const NavState& a, const NavState& b, const StateLayout& layout = {});
/// Manifold mean of weighted states (rotations by iterating in the tangent space of the current estimate).
NavState weighted_mean(const std::vector<NavState>& xs, const std::vector<double>& w, const NavState& start,
                       const StateLayout& layout = {});

/// The state tau seconds later (tau may be negative), to first order: p + v tau, q exp(omega tau),
/// v + a tau, with omega the bias-corrected body rate and a_world = R (f - b_a) + g the world
/// acceleration from the body specific force f. Used to move a measurement by a time offset.
NavState advance(const NavState& x, double tau_s, const Eigen::Vector3d& gyro_body, const Eigen::Vector3d& accel_body,
                 double gravity_mps2);

}  // namespace mrio
