#include "estimator/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio {

namespace {

// A unit quaternion stored as given stays bit-identical (so files round-trip); anything further from
// unit length than rounding explains is normalised.
Eigen::Quaterniond normalised(const Eigen::Quaterniond& q) {
  const double n2 = q.squaredNorm();
  if (std::fabs(n2 - 1.0) <= 4e-16) return q;
  return Eigen::Quaterniond(q.coeffs() / std::sqrt(n2));
}

constexpr double kMaxQuaternionNormError = 1e-2;

}  // namespace

Eigen::Isometry3d StampedPose::T_world_body() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q_world_body.normalized().toRotationMatrix();
  T.translation() = p_world;
  return T;
}

StampedPose StampedPose::from_isometry(TimeNs t, const Eigen::Isometry3d& T) {
  StampedPose s;
  s.t = t;
  s.p_world = T.translation();
  s.q_world_body = Eigen::Quaterniond(T.linear()).normalized();
  return s;
}

Trajectory::Trajectory(std::vector<StampedPose> poses) {
  poses_.reserve(poses.size());
  for (const auto& p : poses) push_back(p);
}

void Trajectory::push_back(const StampedPose& pose) {
  if (!poses_.empty() && pose.t <= poses_.back().t) {
    throw Error("trajectory: pose at t=" + format_seconds(pose.t) +
                " s is not after the previous pose at t=" + format_seconds(poses_.back().t) + " s");
  }
  const double n = pose.q_world_body.norm();
  if (!std::isfinite(n) || std::fabs(n - 1.0) > kMaxQuaternionNormError || !pose.p_world.allFinite()) {
    throw Error("trajectory: pose at t=" + format_seconds(pose.t) + " s is not finite or has a non-unit quaternion");
  }
  StampedPose p = pose;
  p.q_world_body = normalised(pose.q_world_body);
  poses_.push_back(p);
}

std::optional<StampedPose> Trajectory::interpolate(TimeNs t) const {
  if (poses_.empty() || t < poses_.front().t || t > poses_.back().t) return std::nullopt;
  auto it =
      std::lower_bound(poses_.begin(), poses_.end(), t, [](const StampedPose& p, TimeNs time) { return p.t < time; });
  if (it->t == t) return *it;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double s = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  StampedPose out;
  out.t = t;
  out.p_world = (1.0 - s) * a.p_world + s * b.p_world;
  out.q_world_body = a.q_world_body.slerp(s, b.q_world_body).normalized();
  return out;
}

double Trajectory::path_length() const {
  double d = 0.0;
  for (std::size_t i = 1; i < poses_.size(); ++i) d += (poses_[i].p_world - poses_[i - 1].p_world).norm();
  return d;
}

namespace {

Trajectory read_tum_lines(LineReader& reader) {
  std::string line;
  static const char* kColumns[8] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  Trajectory traj;
  while (reader.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const auto f = split_whitespace(t);
    if (f.size() != 8) {
      reader.fail("expected 8 fields 'timestamp tx ty tz qx qy qz qw', found " + std::to_string(f.size()));
    }
    StampedPose p;
    p.t = reader.parse_seconds_field(f[0], kColumns[0]);
    p.p_world = {reader.parse_double(f[1], kColumns[1]), reader.parse_double(f[2], kColumns[2]),
                 reader.parse_double(f[3], kColumns[3])};
    // TUM order is x y z w; Eigen's constructor takes w first.
    p.q_world_body = Eigen::Quaterniond(reader.parse_double(f[7], kColumns[7]), reader.parse_double(f[4], kColumns[4]),
                                        reader.parse_double(f[5], kColumns[5]), reader.parse_double(f[6], kColumns[6]));
    const double n = p.q_world_body.norm();
    if (std::fabs(n - 1.0) > kMaxQuaternionNormError) {
      reader.fail("quaternion has norm " + format_double(n) + ", expected a unit quaternion");
    }
    if (!traj.empty() && p.t <= traj.poses().back().t) {
      reader.fail("time " + format_seconds(p.t) + " s is not after the previous pose's " +
                  format_seconds(traj.poses().back().t) + " s (time must increase)");
    }
    traj.push_back(p);
  }
  return traj;
}

}  // namespace

Trajectory read_tum(const std::string& path) {
  LineReader reader(path);
  return read_tum_lines(reader);
}

Trajectory read_tum(std::istream& in, const std::string& name) {
  LineReader reader(in, name);
  return read_tum_lines(reader);
}

const char* const kTumHeader = "# timestamp tx ty tz qx qy qz qw\n";

std::string tum_row(const StampedPose& p) {
  const auto& q = p.q_world_body;
  std::string row = format_seconds(p.t);
  for (double v : {p.p_world.x(), p.p_world.y(), p.p_world.z(), q.x(), q.y(), q.z(), q.w()}) {
    row.push_back(' ');
    row += format_double(v);
  }
  row.push_back('\n');
  return row;
}

void write_tum(std::ostream& out, const Trajectory& trajectory) {
  out << kTumHeader;
  for (const auto& p : trajectory) out << tum_row(p);
}

void write_tum(const std::string& path, const Trajectory& trajectory) {
  auto out = open_for_writing(path);
  write_tum(out, trajectory);
  out.flush();
  if (!out) throw Error(path + ": write failed");
}

Trajectory shifted(const Trajectory& trajectory, TimeNs dt) {
  std::vector<StampedPose> poses = trajectory.poses();
  for (auto& p : poses) p.t += dt;
  return Trajectory(std::move(poses));
}

}  // namespace mrio
