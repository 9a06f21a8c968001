#pragma once
/// Stamped SE(3) poses, trajectories with interpolation, and the TUM trajectory file format.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "estimator/time.hpp"

namespace mrio {

/// A pose T_world_body at time t: position of the body origin in world and rotation body -> world.
struct StampedPose {
  TimeNs t = 0;                                                      ///< time [ns]
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();                 ///< position [m], world frame
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();  ///< unit quaternion, body -> world

  /// The pose as a rigid transform T_world_body.
  Eigen::Isometry3d T_world_body() const;
  /// Builds a stamped pose from a rigid transform.
  static StampedPose from_isometry(TimeNs t, const Eigen::Isometry3d& T_world_body);
};

/// `q` normalised as a Trajectory stores it: unchanged when within rounding of unit length, divided by its
/// norm otherwise.
Eigen::Quaterniond normalised_quaternion(const Eigen::Quaterniond& q);

/// A time-ordered sequence of poses (strictly increasing time).
class Trajectory {
 public:
  Trajectory() = default;
  /// Throws Error if the times are not strictly increasing or a quaternion is not unit length.
  explicit Trajectory(std::vector<StampedPose> poses);

  /// Appends a pose; throws Error if its time is not after the last one.
  void push_back(const StampedPose& pose);

  std::size_t size() const { return poses_.size(); }
  bool empty() const { return poses_.empty(); }
  const StampedPose& operator[](std::size_t i) const { return poses_[i]; }
  const std::vector<StampedPose>& poses() const { return poses_; }
  std::vector<StampedPose>::const_iterator begin() const { return poses_.begin(); }
  std::vector<StampedPose>::const_iterator end() const { return poses_.end(); }

  /// Pose at time t, linear in position and slerp in rotation between the two neighbouring poses.
  /// nullopt outside [first time, last time] or when empty.
  std::optional<StampedPose> interpolate(TimeNs t) const;

  /// Sum of the distances between consecutive positions [m].
  double path_length() const;

 private:
  std::vector<StampedPose> poses_;
};

/// Reads a TUM file ("timestamp tx ty tz qx qy qz qw", '#' comments, blank lines skipped).
/// Throws ParseError "file:line: what" for a wrong field count, a non-number, a non-finite value,
/// a quaternion far from unit length, or a time that does not increase.
Trajectory read_tum(const std::string& path);
/// As read_tum, from a stream; `name` appears in messages.
Trajectory read_tum(std::istream& in, const std::string& name);

/// Reads a EuRoC pose CSV (`state_groundtruth_estimate0/data.csv`, `vicon0/data.csv`, `leica0` has no
/// rotation and is refused): "#timestamp [ns], p_RS_R_x [m], p_RS_R_y, p_RS_R_z, q_RS_w, q_RS_x, q_RS_y,
/// q_RS_z[, more columns ignored]"; integer nanoseconds, quaternion w first. Errors as read_tum's.
Trajectory read_euroc(const std::string& path);

/// Reads a KITTI odometry poses file: per line the 3x4 matrix [R | t] of T_world_camera, row by row (12
/// numbers). KITTI has no timestamps: with `times_path` (KITTI's times.txt, one time [s] per line, as
/// many as poses) pose i gets line i's time, without it i seconds, so that two KITTI files pair by index
/// (as evo compares them). Refuses a 3x3 part that is not a rotation.
Trajectory read_kitti(const std::string& path, const std::string& times_path = "");

enum class TrajectoryFormat { kAuto, kTum, kEuroc, kKitti };
/// "auto", "tum", "euroc" or "kitti"; nullopt for anything else.
std::optional<TrajectoryFormat> parse_trajectory_format(std::string_view name);
/// The format of a trajectory file from its first pose line: commas -> EuRoC, 8 fields -> TUM, 12 ->
/// KITTI; throws naming the line otherwise, or for a file without poses.
TrajectoryFormat detect_trajectory_format(const std::string& path);
/// Reads any of the formats above (kAuto: detected). `kitti_times` only with a KITTI file.
Trajectory read_trajectory(const std::string& path, TrajectoryFormat format, const std::string& kitti_times = "");

/// Writes a TUM file: times with nine decimals, numbers in shortest round-trip form.
void write_tum(const std::string& path, const Trajectory& trajectory);

/// The header line write_tum() starts with, and one pose as write_tum() writes it (with the newline), for
/// writers that append pose by pose.
extern const char* const kTumHeader;
std::string tum_row(const StampedPose& pose);

/// The same poses with `dt` added to every timestamp (moving a trajectory onto another clock).
Trajectory shifted(const Trajectory& trajectory, TimeNs dt);
void write_tum(std::ostream& out, const Trajectory& trajectory);

}  // namespace mrio
