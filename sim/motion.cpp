#include "sim/motion.hpp"

#include <algorithm>
#include <cmath>

#include "estimator/error.hpp"

namespace mrio::sim {

namespace {

// What a planned motion may last, and the finest knot interval: hostile or mistyped input (a 1e9 m straight,
// a 1e-9 s knot interval, a 1e300 s pause) is refused instead of planned without bound.
constexpr double kMaxMotionS = 4.0 * 3600.0;
constexpr double kMinKnotIntervalS = 1e-3;

// Kinematic sampler: walks the primitives at the knot interval with speed and yaw-rate limits, braking so
// that every stop (turn, pause, end) is reached at rest.
class Planner {
 public:
  explicit Planner(const MotionConfig& c) : c_(c) {}

  using Knot = MotionTrajectory::Knot;
  std::vector<Knot> run() {
    const int rest = std::max(3, knots_for(c_.rest_s, "the rest"));
    Knot s;
    s << c_.start_xy.x(), c_.start_xy.y(), c_.start_yaw_rad, 0.0, 0.0;
    for (int i = 0; i < rest; ++i) push(s);
    x_ = s;
    for (std::size_t k = 0; k < c_.segments.size(); ++k) {
      segment_ = k;
      run_segment(k);
    }
    for (int i = 0; i < rest; ++i) push(x_);
    return out_;
  }

 private:
  std::string where() const { return "motion segment " + std::to_string(segment_ + 1); }
  [[noreturn]] void too_long(const std::string& what) const {
    throw Error("motion: " + what + " makes the motion last more than " + std::to_string(static_cast<int>(kMaxMotionS)) +
                " s, the most a scenario may");
  }
  // Knots for a stay of `seconds` (rounded up, or to the nearest), checked before the conversion: a double
  // beyond int's range is undefined behaviour.
  int knots_for(double seconds, const std::string& what, bool nearest = false) const {
    if (!(seconds <= kMaxMotionS)) too_long(what);
    const double n = seconds / c_.knot_interval_s;
    return static_cast<int>(nearest ? std::round(n) : std::ceil(n));
  }
  void push(const Knot& x) {
    if (static_cast<double>(out_.size()) * c_.knot_interval_s > kMaxMotionS) too_long(where());
    out_.push_back(x);
  }
  static bool moving(const MotionSegment& s) {
    return s.type == MotionSegment::Type::kStraight || s.type == MotionSegment::Type::kArc;
  }
  double cruise(const MotionSegment& s) const { return s.speed_mps > 0.0 ? s.speed_mps : c_.speed_mps; }
  double entry_limit(std::size_t k) const {
    if (k >= c_.segments.size()) return 0.0;
    return moving(c_.segments[k]) ? cruise(c_.segments[k]) : 0.0;
  }

  void run_segment(std::size_t k) {
    const MotionSegment& seg = c_.segments[k];
    const double dt = c_.knot_interval_s;
    if (seg.type == MotionSegment::Type::kPause) {
      const int n = knots_for(seg.duration_s, where() + " (pause)", true);
      for (int i = 0; i < n; ++i) push(x_);
      return;
    }
    if (seg.type == MotionSegment::Type::kTurn) {
      const double rate = seg.rate_rad_s > 0.0 ? seg.rate_rad_s : c_.turn_rate_rad_s;
      const double total = std::fabs(seg.angle_rad), sign = seg.angle_rad >= 0.0 ? 1.0 : -1.0;
      double done = 0.0, w = 0.0;
      while (done < total - 1e-9) {
        const double rem = total - done;
        const double allowed = std::min(rate, std::sqrt(2.0 * c_.max_yaw_accel_rad_s2 * rem));
        w = std::min(w + c_.max_yaw_accel_rad_s2 * dt, std::max(allowed, 0.02));
        const double step = std::min(w * dt, rem);
        done += step;
        x_.z() += sign * step;
        push(x_);
      }
      return;
    }
    const double length =
        seg.type == MotionSegment::Type::kStraight ? seg.length_m : std::fabs(seg.angle_rad) * seg.radius_m;
    const double curvature =
        seg.type == MotionSegment::Type::kArc ? (seg.angle_rad >= 0.0 ? 1.0 : -1.0) / seg.radius_m : 0.0;
    const double v_next = entry_limit(k + 1);
    // A ramp climbs with the path and pitches the body nose up (ZYX pitch is positive nose down).
    x_[4] = -std::atan(seg.grade);
    double done = 0.0;
    while (done < length - 1e-9) {
      const double rem = length - done;
      const double allowed = std::min(cruise(seg), std::sqrt(v_next * v_next + 2.0 * c_.max_accel_mps2 * rem));
      if (v_ < allowed) {
        v_ = std::min(v_ + c_.max_accel_mps2 * dt, allowed);
      } else {
        v_ = std::max(v_ - c_.max_accel_mps2 * dt, allowed);
      }
      v_ = std::max(v_, 0.02);
      const double ds = std::min(v_ * dt, rem);
      // Exact integration of a constant-curvature step.
      const double dyaw = curvature * ds;
      if (std::fabs(dyaw) < 1e-12) {
        x_.x() += ds * std::cos(x_.z());
        x_.y() += ds * std::sin(x_.z());
      } else {
        x_.x() += (std::sin(x_.z() + dyaw) - std::sin(x_.z())) / curvature;
        x_.y() += (std::cos(x_.z()) - std::cos(x_.z() + dyaw)) / curvature;
      }
      x_.z() += dyaw;
      x_[3] += seg.grade * ds;
      done += ds;
      push(x_);
    }
    x_[4] = 0.0;  // level again where the next segment does not climb
    if (!moving(k + 1 < c_.segments.size() ? c_.segments[k + 1] : MotionSegment{MotionSegment::Type::kPause})) v_ = 0.0;
  }

  const MotionConfig& c_;
  std::size_t segment_ = 0;
  std::vector<Knot> out_;
  Knot x_ = Knot::Zero();
  double v_ = 0.0;
};

Eigen::Matrix3d rotation_zyx(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

MotionTrajectory::MotionTrajectory(const MotionConfig& config) : config_(config) {
  if (!(config_.knot_interval_s >= kMinKnotIntervalS))
    throw Error("motion: knot interval must be at least " + std::to_string(kMinKnotIntervalS) + " s");
  if (config_.speed_mps <= 0.0 || config_.max_accel_mps2 <= 0.0)
    throw Error("motion: speed and acceleration must be positive");
  for (std::size_t i = 0; i < config_.segments.size(); ++i) {
    const auto& s = config_.segments[i];
    const std::string where = "motion segment " + std::to_string(i + 1) + ": ";
    if (s.type == MotionSegment::Type::kStraight && s.length_m <= 0.0) throw Error(where + "straight needs length > 0");
    if (s.type == MotionSegment::Type::kArc && (s.radius_m <= 0.0 || s.angle_rad == 0.0))
      throw Error(where + "arc needs radius > 0 and a non-zero angle");
    if (s.type == MotionSegment::Type::kTurn && s.angle_rad == 0.0) throw Error(where + "turn needs a non-zero angle");
    if (s.type == MotionSegment::Type::kPause && s.duration_s <= 0.0) throw Error(where + "pause needs duration > 0");
    if (!(std::fabs(s.grade) <= 0.3)) throw Error(where + "grade must be within -0.3..0.3");
    if (s.grade != 0.0 && s.type != MotionSegment::Type::kStraight && s.type != MotionSegment::Type::kArc)
      throw Error(where + "only a straight or an arc climbs");
  }
  control_ = Planner(config_).run();
  duration_s_ = static_cast<double>(control_.size() - 3) * config_.knot_interval_s;
  // Path length by fine quadrature of the spline speed.
  const int n = static_cast<int>(duration_s_ / 0.01) + 1;
  for (int i = 0; i < n; ++i)
    path_length_m_ += planar((i + 0.5) * duration_s_ / n).dp.head<2>().norm() * duration_s_ / n;
}

MotionTrajectory::Planar MotionTrajectory::planar(double t) const {
  const double dt = config_.knot_interval_s;
  t = std::clamp(t, 0.0, duration_s_);
  const int segments = static_cast<int>(control_.size()) - 3;
  int i = std::min(static_cast<int>(std::floor(t / dt)), segments - 1);
  const double u = t / dt - i;
  const Knot &c0 = control_[i], &c1 = control_[i + 1], &c2 = control_[i + 2], &c3 = control_[i + 3];
  const double u2 = u * u, u3 = u2 * u, w = 1.0 - u;
  Planar p;
  // Uniform cubic B-spline basis and its first two derivatives (de Boor).
  p.p = (w * w * w * c0 + (3 * u3 - 6 * u2 + 4) * c1 + (-3 * u3 + 3 * u2 + 3 * u + 1) * c2 + u3 * c3) / 6.0;
  p.dp = (-3 * w * w * c0 + (9 * u2 - 12 * u) * c1 + (-9 * u2 + 6 * u + 3) * c2 + 3 * u2 * c3) / (6.0 * dt);
  p.ddp = (6 * w * c0 + (18 * u - 12) * c1 + (-18 * u + 6) * c2 + 6 * u * c3) / (6.0 * dt * dt);
  return p;
}

Envelope vibration_envelope(const VibrationConfig& vib, double t, double duration_s) {
  // Quintic smoothstep s(x) = 10x^3 - 15x^4 + 6x^5: zero first and second derivatives at both ends.
  auto step = [fade = std::max(vib.fade_s, 1e-3)](double x, double sign) {
    const double u = std::clamp(x / fade, 0.0, 1.0);
    Envelope s;
    s.e = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
    if (u > 0.0 && u < 1.0) {
      s.de = sign * 30.0 * u * u * (1.0 - u) * (1.0 - u) / fade;
      s.dde = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (fade * fade);
    }
    return s;
  };
  Envelope rise = vib.start_s > 0.0 ? step(t - vib.start_s, 1.0) : Envelope{};
  const double end = vib.end_s > 0.0 ? vib.end_s : duration_s + 2.0 * vib.fade_s;
  const Envelope fall = step(end - t, -1.0);  // e(end - t): its derivative in t changes sign, its second does not
  Envelope out;
  out.e = rise.e * fall.e;
  out.de = rise.de * fall.e + rise.e * fall.de;
  out.dde = rise.dde * fall.e + 2.0 * rise.de * fall.de + rise.e * fall.dde;
  return out;
}

MotionState MotionTrajectory::state(double t) const {
  t = std::clamp(t, 0.0, duration_s_);
  const Planar p = planar(t);
  const VibrationConfig& vib = config_.vibration;
  const double A = vib.roll_pitch_amplitude_deg * M_PI / 180.0;
  const double w = 2.0 * M_PI * vib.frequency_hz;
  // Roll, pitch and z vibrate at incommensurate multiples of the base frequency.
  const double wr = w, wp = 1.31 * w, wz = 0.87 * w;
  double roll = A * std::sin(wr * t), droll = A * wr * std::cos(wr * t), ddroll = -A * wr * wr * std::sin(wr * t);
  double pitch = A * std::sin(wp * t + 0.7) + p.p[4], dpitch = A * wp * std::cos(wp * t + 0.7) + p.dp[4],
         ddpitch = -A * wp * wp * std::sin(wp * t + 0.7) + p.ddp[4];
  const double Z = vib.z_amplitude_m;
  double z = config_.height_m + p.p[3] + Z * std::sin(wz * t + 1.3), dz = Z * wz * std::cos(wz * t + 1.3) + p.dp[3],
         ddz = -Z * wz * wz * std::sin(wz * t + 1.3) + p.ddp[3];
  if (vib.windowed()) {
    // The envelope e(t) and its derivatives; each vibration term a e sin(w t + phi) with its exact derivatives.
    const Envelope e = vibration_envelope(vib, t, duration_s_);
    auto term = [&](double a, double w_, double phi, double& x, double& dx, double& ddx) {
      const double sn = std::sin(w_ * t + phi), cs = std::cos(w_ * t + phi);
      x = a * e.e * sn;
      dx = a * (e.de * sn + e.e * w_ * cs);
      ddx = a * (e.dde * sn + 2.0 * e.de * w_ * cs - e.e * w_ * w_ * sn);
    };
    term(A, wr, 0.0, roll, droll, ddroll);
    term(A, wp, 0.7, pitch, dpitch, ddpitch);
    term(Z, wz, 1.3, z, dz, ddz);
    pitch += p.p[4], dpitch += p.dp[4], ddpitch += p.ddp[4];
    z += config_.height_m + p.p[3], dz += p.dp[3], ddz += p.ddp[3];
  }
  const double yaw = p.p.z(), dyaw = p.dp.z(), ddyaw = p.ddp.z();

  MotionState s;
  s.T_world_body.linear() = rotation_zyx(yaw, pitch, roll);
  s.T_world_body.translation() = Eigen::Vector3d(p.p.x(), p.p.y(), z);
  s.v_world = Eigen::Vector3d(p.dp.x(), p.dp.y(), dz);
  s.a_world = Eigen::Vector3d(p.ddp.x(), p.ddp.y(), ddz);
  // Body rates of ZYX Euler angles, and their exact time derivative.
  const double sr = std::sin(roll), cr = std::cos(roll), sp = std::sin(pitch), cp = std::cos(pitch);
  s.omega_body = Eigen::Vector3d(droll - dyaw * sp, dpitch * cr + dyaw * sr * cp, -dpitch * sr + dyaw * cr * cp);
  s.alpha_body = Eigen::Vector3d(
      ddroll - ddyaw * sp - dyaw * cp * dpitch,
      ddpitch * cr - dpitch * sr * droll + ddyaw * sr * cp + dyaw * (cr * droll * cp - sr * sp * dpitch),
      -ddpitch * sr - dpitch * cr * droll + ddyaw * cr * cp + dyaw * (-sr * droll * cp - cr * sp * dpitch));
  return s;
}

}  // namespace mrio::sim
