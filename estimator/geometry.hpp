#pragma once
/// Rotation helpers shared by the estimator, the simulator and the evaluation (SO(3), quaternions).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mrio {

/// Skew-symmetric matrix [v]x, so that skew(a) * b == a.cross(b).
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

/// SO(3) exponential: rotation vector (axis * angle, rad) to rotation matrix (Rodrigues).
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& rotation_vector);

/// SO(3) logarithm: rotation matrix to rotation vector (rad), accurate near 0 and near pi.
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);

/// Rotation angle of R in [0, pi] rad, computed with atan2 so it stays accurate for tiny angles.
double rotation_angle(const Eigen::Matrix3d& R);

/// Closest rotation matrix to M in the Frobenius norm (SVD projection with det = +1).
Eigen::Matrix3d project_to_so3(const Eigen::Matrix3d& M);

/// Degrees from radians and back.
constexpr double rad_to_deg(double rad) {
  return rad * 57.295779513082320876798154814105;
}
constexpr double deg_to_rad(double deg) {
  return deg * 0.017453292519943295769236907684886;
}

}  // namespace mrio
