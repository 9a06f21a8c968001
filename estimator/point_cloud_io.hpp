#pragma once
/// Point clouds to the files other tools open: PCD v0.7 (PCL, CloudCompare) and PLY 1.0 (MeshLab,
/// Open3D, CloudCompare), both binary little-endian with float32 x, y, z and intensity (PCL's PointXYZI).
/// Written here without PCL, so that no caller pulls PCL's headers in.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace mrio {

struct CloudPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< position [m]
  double intensity = 0.0;                        ///< e.g. SNR [dB]
};

/// Writes a PCD v0.7 file (`DATA binary`, one row, fields x y z intensity, viewpoint identity). Throws
/// Error naming the path when it cannot write or a value is not finite.
void write_pcd(const std::string& path, const std::vector<CloudPoint>& points);
/// Writes a PLY 1.0 file (`binary_little_endian`, element vertex with float x y z intensity).
void write_ply(const std::string& path, const std::vector<CloudPoint>& points);

}  // namespace mrio
