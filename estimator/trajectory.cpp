#include "estimator/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio {

namespace {

constexpr double kMaxQuaternionNormError = 1e-2;

}  // namespace

// A unit quaternion stored as given stays bit-identical (so files round-trip); anything further from
// unit length than rounding explains is normalised.
Eigen::Quaterniond normalised_quaternion(const Eigen::Quaterniond& q) {
  const double n2 = q.squaredNorm();
  if (std::fabs(n2 - 1.0) <= 4e-16) return q;
  return Eigen::Quaterniond(q.coeffs() / std::sqrt(n2));
}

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
  p.q_world_body = normalised_quaternion(pose.q_world_body);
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

// The next line that holds data, trimmed, into `t` (blank lines and '#' comments skipped, as every
// trajectory format here allows); false at the end of the file.
bool next_data_line(LineReader& reader, std::string& line, std::string_view& t) {
  while (reader.next(line)) {
    t = trim(line);
    if (!t.empty() && t.front() != '#') return true;
  }
  return false;
}

// The checks every trajectory format shares: a unit quaternion (within rounding of the file's digits) and
// time that increases, each named at the line.
void append_pose(LineReader& reader, Trajectory& traj, const StampedPose& p) {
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

Trajectory read_tum_lines(LineReader& reader) {
  std::string line;
  static const char* kColumns[8] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  Trajectory traj;
  std::string_view t;
  while (next_data_line(reader, line, t)) {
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
    append_pose(reader, traj, p);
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

Trajectory read_euroc(const std::string& path) {
  LineReader reader(path);
  static const char* kColumns[8] = {"timestamp", "p_RS_R_x", "p_RS_R_y", "p_RS_R_z",
                                    "q_RS_w",    "q_RS_x",   "q_RS_y",   "q_RS_z"};
  Trajectory traj;
  std::string line;
  std::string_view t;
  while (next_data_line(reader, line, t)) {
    const auto f = split(t, ',');
    if (f.size() < 8) {
      reader.fail("expected at least 8 comma-separated fields 'timestamp [ns], p_RS_R_x, p_RS_R_y, p_RS_R_z, q_RS_w, "
                  "q_RS_x, q_RS_y, q_RS_z', found " +
                  std::to_string(f.size()));
    }
    StampedPose p;
    p.t = reader.parse_int(trim(f[0]), kColumns[0]);
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = reader.parse_double(trim(f[i + 1]), kColumns[i + 1]);
    p.p_world = {v[0], v[1], v[2]};
    p.q_world_body = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);  // EuRoC stores w first, as Eigen takes it
    append_pose(reader, traj, p);
  }
  return traj;
}

Trajectory read_kitti(const std::string& path, const std::string& times_path) {
  std::vector<TimeNs> times;
  if (!times_path.empty()) {
    LineReader tr(times_path);
    std::string line;
    std::string_view t;
    while (next_data_line(tr, line, t)) {
      const auto f = split_whitespace(t);
      if (f.size() != 1) tr.fail("expected one timestamp [s] per line, found " + std::to_string(f.size()) + " fields");
      times.push_back(tr.parse_seconds_field(f[0], "timestamp"));
    }
  }
  LineReader reader(path);
  Trajectory traj;
  std::string line;
  std::size_t index = 0;
  std::string_view t;
  while (next_data_line(reader, line, t)) {
    const auto f = split_whitespace(t);
    if (f.size() != 12) {
      reader.fail("expected 12 fields (a 3x4 matrix [R | t], row by row), found " + std::to_string(f.size()));
    }
    Eigen::Matrix<double, 3, 4> m;
    static const char* kEntries[12] = {"r11", "r12", "r13", "r14", "r21", "r22", "r23", "r24", "r31", "r32", "r33", "r34"};
    for (int i = 0; i < 12; ++i) m(i / 4, i % 4) = reader.parse_double(f[i], kEntries[i]);
    const Eigen::Matrix3d R = m.leftCols<3>();
    const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orthogonality > kMaxQuaternionNormError || R.determinant() < 0.0) {
      reader.fail("the 3x3 part is not a rotation (|R^T R - I| = " + format_double(orthogonality) +
                  ", det = " + format_double(R.determinant()) + ")");
    }
    if (!times_path.empty() && index >= times.size()) {
      reader.fail("pose " + std::to_string(index + 1) + " has no timestamp: " + times_path + " holds " +
                  std::to_string(times.size()));
    }
    StampedPose p;
    p.t = times_path.empty() ? static_cast<TimeNs>(index) * kNsPerSecond : times[index];
    p.p_world = m.col(3);
    p.q_world_body = Eigen::Quaterniond(R).normalized();
    append_pose(reader, traj, p);
    ++index;
  }
  if (!times_path.empty() && index != times.size()) {
    throw Error(times_path + ": holds " + std::to_string(times.size()) + " timestamps, " + path + " " +
                std::to_string(index) + " poses");
  }
  return traj;
}

std::optional<TrajectoryFormat> parse_trajectory_format(std::string_view name) {
  if (name == "auto") return TrajectoryFormat::kAuto;
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "euroc") return TrajectoryFormat::kEuroc;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  return std::nullopt;
}

TrajectoryFormat detect_trajectory_format(const std::string& path) {
  LineReader reader(path);
  std::string line;
  std::string_view t;
  while (next_data_line(reader, line, t)) {
    if (t.find(',') != std::string_view::npos) return TrajectoryFormat::kEuroc;
    const std::size_t n = split_whitespace(t).size();
    if (n == 8) return TrajectoryFormat::kTum;
    if (n == 12) return TrajectoryFormat::kKitti;
    reader.fail("cannot tell the trajectory format: " + std::to_string(n) +
                " whitespace-separated fields (TUM has 8, KITTI 12; EuRoC is comma-separated)");
  }
  throw Error(path + ": no poses (cannot tell the trajectory format of an empty file)");
}

Trajectory read_trajectory(const std::string& path, TrajectoryFormat format, const std::string& kitti_times) {
  if (format == TrajectoryFormat::kAuto) format = detect_trajectory_format(path);
  if (!kitti_times.empty() && format != TrajectoryFormat::kKitti)
    throw Error(path + ": a times file only goes with a KITTI trajectory (this one reads as " +
                (format == TrajectoryFormat::kTum ? "TUM" : "EuRoC") + ", which has its own timestamps)");
  switch (format) {
    case TrajectoryFormat::kEuroc: return read_euroc(path);
    case TrajectoryFormat::kKitti: return read_kitti(path, kitti_times);
    default: return read_tum(path);
  }
}

Trajectory shifted(const Trajectory& trajectory, TimeNs dt) {
  std::vector<StampedPose> poses = trajectory.poses();
  for (auto& p : poses) p.t += dt;
  return Trajectory(std::move(poses));
}

}  // namespace mrio
