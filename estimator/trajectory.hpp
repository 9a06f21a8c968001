#pragma once
/// Stamped SE(3) poses, trajectories with interpolation, and the TUM trajectory file format.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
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
