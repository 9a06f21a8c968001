#include "estimator/point_cloud_io.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio {

namespace {

// The points as float32 x, y, z, intensity, little-endian whatever the host's order.
std::string float_records(const std::string& path, const std::vector<CloudPoint>& points) {
  std::string out;
  out.reserve(points.size() * 16);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& q = points[i];
    if (!q.p.allFinite() || !std::isfinite(q.intensity))
      throw Error(path + ": point " + std::to_string(i) + " is not finite");
    for (double v : {q.p.x(), q.p.y(), q.p.z(), q.intensity}) {
      const float f = static_cast<float>(v);
      std::uint32_t bits;
      std::memcpy(&bits, &f, 4);
      for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((bits >> (8 * b)) & 0xFF));
    }
  }
  return out;
}

}  // namespace

void write_pcd(const std::string& path, const std::vector<CloudPoint>& points) {
  const std::string n = std::to_string(points.size());
  write_text_file(path, "# .PCD v0.7 - Point Cloud Data file format\n"
                        "VERSION 0.7\n"
                        "FIELDS x y z intensity\n"
                        "SIZE 4 4 4 4\n"
                        "TYPE F F F F\n"
                        "COUNT 1 1 1 1\n"
                        "WIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA binary\n" +
                            float_records(path, points));
}

void write_ply(const std::string& path, const std::vector<CloudPoint>& points) {
  write_text_file(path, "ply\n"
                        "format binary_little_endian 1.0\n"
                        "comment written by milli-rio\n"
                        "element vertex " + std::to_string(points.size()) + "\n"
                        "property float x\nproperty float y\nproperty float z\nproperty float intensity\n"
                        "end_header\n" + float_records(path, points));
}

}  // namespace mrio
