#include "tools/calibrate/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "estimator/doppler.hpp"
#include "estimator/error.hpp"
#include "estimator/geometry.hpp"

namespace mrio::calib {

namespace {

Eigen::Isometry3d pose_at(const Trajectory& tr, TimeNs t) {
  const auto p = tr.interpolate(t);
  if (!p) throw Error("calibration: time " + format_seconds(t) + " s lies outside a trajectory");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p->q_world_body.toRotationMatrix();
  T.translation() = p->p_world;
  return T;
}

double rotation_deg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI;
}

/// The position of the extremum at curve[k] refined by the parabola through it and its neighbours
/// (kept on the grid point when the neighbours do not bracket an extremum of that kind).
double refine_extremum(const std::vector<std::pair<double, double>>& curve, std::size_t k, double step, bool maximum) {
  if (k == 0 || k + 1 >= curve.size()) return k < curve.size() ? curve[k].first : 0.0;
  const double y0 = curve[k - 1].second, y1 = curve[k].second, y2 = curve[k + 1].second;
  const double den = y0 - 2 * y1 + y2;
  if (maximum ? den >= 0 : den <= 0) return curve[k].first;
  return curve[k].first + 0.5 * step * (y0 - y2) / den;
}

cv::Mat to_cv(const Eigen::Matrix3d& R) {
  cv::Mat m(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.at<double>(i, j) = R(i, j);
  return m;
}
cv::Mat to_cv(const Eigen::Vector3d& t) {
  cv::Mat m(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) m.at<double>(i) = t[i];
  return m;
}

}  // namespace

Trajectory radar_odometry(const Dataset& ds, const MatcherConfig& mc, double min_snr_db) {
  ScanMatcher matcher(mc);
  Trajectory out;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity(), delta = Eigen::Isometry3d::Identity();
  for (const auto& scan : ds.radar) {
    std::vector<Eigen::Vector3d> pts;
    for (const auto& d : scan.detections)
      if (d.snr_db >= min_snr_db && d.p_radar.allFinite()) pts.push_back(d.p_radar);
    const Eigen::Isometry3d guess = T * delta;  // constant velocity: the last frame's motion again
    Eigen::Isometry3d next = guess;
    if (matcher.has_map()) {
      const ScanMatchResult r = matcher.match(pts, guess);
      if (r.converged) next = r.T_world_body;
    }
    delta = T.inverse() * next;
    T = next;
    matcher.maybe_add_keyframe(pts, T, ns_to_seconds(scan.t));
    out.push_back(StampedPose::from_isometry(scan.t, T));
  }
  return out;
}

double angular_speed(const Trajectory& tr, TimeNs t, TimeNs h) {
  const auto a = tr.interpolate(t - h), b = tr.interpolate(t + h);
  if (!a || !b) return std::numeric_limits<double>::quiet_NaN();
  return Eigen::AngleAxisd(a->q_world_body.conjugate() * b->q_world_body).angle() / ns_to_seconds(2 * h);
}

TimeOffsetResult estimate_time_offset(const Trajectory& radar, const std::vector<ImuSample>& imu, double max_offset_s,
                                      double step_s) {
  if (radar.size() < 10 || imu.size() < 10) throw Error("time offset: too few radar poses or IMU samples");
  // IMU angular speed, averaged over the same +-h the radar's central difference spans.
  const TimeNs h = seconds_to_ns(0.1);
  std::vector<TimeNs> it;
  std::vector<double> cum{0.0};
  for (const auto& s : imu) {
    it.push_back(s.t);
    cum.push_back(cum.back() + s.gyro.norm());
  }
  auto imu_speed = [&](TimeNs t) {
    const auto lo = std::lower_bound(it.begin(), it.end(), t - h), hi = std::upper_bound(it.begin(), it.end(), t + h);
    const auto i0 = lo - it.begin(), i1 = hi - it.begin();
    if (lo == it.begin() || hi == it.end() || i1 - i0 < 2) return std::numeric_limits<double>::quiet_NaN();
    return (cum[static_cast<std::size_t>(i1)] - cum[static_cast<std::size_t>(i0)]) / static_cast<double>(i1 - i0);
  };
  std::vector<TimeNs> rt;
  std::vector<double> rs;
  for (const auto& p : radar) {
    const double s = angular_speed(radar, p.t, h);
    if (std::isfinite(s)) rt.push_back(p.t), rs.push_back(s);
  }
  auto ncc = [&](double d) {
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    int n = 0;
    for (std::size_t k = 0; k < rt.size(); ++k) {
      const double b = imu_speed(rt[k] - seconds_to_ns(d));
      if (!std::isfinite(b)) continue;
      const double a = rs[k];
      sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b, ++n;
    }
    if (n < 10) return -1.0;
    const double cov = sab / n - sa / n * sb / n, va = saa / n - sa / n * sa / n, vb = sbb / n - sb / n * sb / n;
    return va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : -1.0;
  };
  TimeOffsetResult best{0.0, -2.0};
  std::vector<std::pair<double, double>> curve;
  for (double d = -max_offset_s; d <= max_offset_s + 1e-12; d += step_s) {
    const double c = ncc(d);
    curve.emplace_back(d, c);
    if (c > best.correlation) best = {d, c};
  }
  std::size_t k = 0;
  while (k < curve.size() && curve[k].first != best.offset_s) ++k;
  best.offset_s = refine_extremum(curve, k, step_s, /*maximum=*/true);
  return best;
}

HandEyeResult hand_eye(const Trajectory& body, const Trajectory& radar, const HandEyeConfig& c) {
  if (radar.size() < 3) throw Error("hand-eye: too few radar poses");
  const TimeNs t0 = std::max(radar.poses().front().t, body.poses().front().t);
  const TimeNs t1 = std::min(radar.poses().back().t, body.poses().back().t);
  const TimeNs win = seconds_to_ns(c.window_s), step = seconds_to_ns(c.pose_spacing_s);
  std::vector<Eigen::Quaterniond> qs;
  std::vector<Eigen::Vector3d> ts;
  HandEyeResult out;
  for (TimeNs w0 = t0; w0 + win <= t1; w0 += win / 2) {
    std::vector<cv::Mat> Rg, tg, Rc, tc;
    Eigen::Matrix3d first_body = Eigen::Matrix3d::Identity();
    double max_rot = 0.0;
    for (TimeNs t = w0; t <= w0 + win; t += step) {
      const Eigen::Isometry3d B = pose_at(body, t);
      const Eigen::Isometry3d S = pose_at(radar, t).inverse();  // target (odometry origin) in the radar frame
      if (Rg.empty()) first_body = B.linear();
      max_rot = std::max(max_rot, rotation_deg(first_body.transpose() * B.linear()));
      Rg.push_back(to_cv(Eigen::Matrix3d(B.linear()))), tg.push_back(to_cv(Eigen::Vector3d(B.translation())));
      Rc.push_back(to_cv(Eigen::Matrix3d(S.linear()))), tc.push_back(to_cv(Eigen::Vector3d(S.translation())));
    }
    if (Rg.size() < 3 || max_rot < c.min_rotation_deg) continue;
    cv::Mat R, t;
    cv::calibrateHandEye(Rg, tg, Rc, tc, R, t, cv::CALIB_HAND_EYE_HORAUD);
    Eigen::Matrix3d Re;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Re(i, j) = R.at<double>(i, j);
    qs.emplace_back(Re);
    ts.emplace_back(t.at<double>(0), t.at<double>(1), t.at<double>(2));
    out.poses += static_cast<int>(Rg.size());
  }
  if (qs.empty())
    throw Error("hand-eye: no window of " + std::to_string(c.window_s) + " s turns by " +
                std::to_string(c.min_rotation_deg) + " deg (the motion does not excite the calibration)");
  // Rotation: the normalised sum of sign-aligned quaternions (the chordal mean); translation: medians.
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (const auto& q : qs) sum += (q.coeffs().dot(qs.front().coeffs()) < 0 ? -q.coeffs() : q.coeffs());
  Eigen::Quaterniond mean(sum(3), sum(0), sum(1), sum(2));
  mean.normalize();
  Eigen::Vector3d med;
  for (int i = 0; i < 3; ++i) {
    std::vector<double> v;
    for (const auto& t : ts) v.push_back(t[i]);
    med[i] = median_of(v);
  }
  double r2 = 0, d2 = 0;
  for (std::size_t k = 0; k < qs.size(); ++k) {
    r2 += std::pow(rotation_deg(mean.toRotationMatrix().transpose() * qs[k].toRotationMatrix()), 2);
    d2 += (ts[k] - med).squaredNorm();
  }
  out.windows = static_cast<int>(qs.size());
  out.rotation_spread_deg = std::sqrt(r2 / qs.size());
  out.translation_spread_m = std::sqrt(d2 / ts.size());
  out.T_body_radar.linear() = mean.toRotationMatrix();
  out.T_body_radar.translation() = med;
  return out;
}

namespace {

struct DopplerSample {
  TimeNs t = 0;
  Eigen::Vector3d v_radar;
  Eigen::Matrix3d info;  // inverse covariance
};

/// Body velocity (body frame) and angular velocity at t from the reference, by central differences.
bool body_motion(const Trajectory& body, TimeNs t, Eigen::Vector3d& v_b, Eigen::Vector3d& w_b) {
  const TimeNs h = 10'000'000;  // 10 ms
  const auto a = body.interpolate(t - h), b = body.interpolate(t + h), c = body.interpolate(t);
  if (!a || !b || !c) return false;
  const double dt = ns_to_seconds(2 * h);
  v_b = c->q_world_body.conjugate() * ((b->p_world - a->p_world) / dt);
  const Eigen::AngleAxisd d(a->q_world_body.conjugate() * b->q_world_body);
  w_b = d.axis() * d.angle() / dt;  // in the body frame (right perturbation)
  return true;
}

struct Fit {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // R_br
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // t_br
  double cost = 0.0;                                // horizontal residual sum of squares
  double full_cost = 0.0;                           // weighted 3-D residual sum of squares
  int used = 0;
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Identity();
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Fits R_br, t_br to samples with the reference sampled at t - offset.
Fit fit_extrinsic(const std::vector<DopplerSample>& samples, const Trajectory& body, TimeNs offset,
                  const DopplerCalibConfig& c) {
  std::vector<Eigen::Vector3d> vr, vb, wb;
  std::vector<Eigen::Matrix3d> info;
  for (const auto& s : samples) {
    Eigen::Vector3d v, w;
    if (!body_motion(body, s.t - offset, v, w) || v.norm() < c.min_speed_mps) continue;
    vr.push_back(s.v_radar), vb.push_back(v), wb.push_back(w), info.push_back(s.info);
  }
  Fit f;
  if (vr.size() < 20) throw Error("Doppler calibration: fewer than 20 moving scans with an ego-velocity");
  std::vector<char> keep(vr.size(), 1);
  // Start: alternate Kabsch (R given t) and linear least squares (t given R), unweighted.
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < vr.size(); ++k) M += (vb[k] + wb[k].cross(f.t)) * vr[k].transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    f.R = svd.matrixU() * D * svd.matrixV().transpose();
    Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < vr.size(); ++k) {
      const Eigen::Matrix3d A = skew(wb[k]);  // w x t
      AtA += A.transpose() * A;
      Atb += A.transpose() * (f.R * vr[k] - vb[k]);
    }
    f.t = (AtA + 1e-9 * Eigen::Matrix3d::Identity()).ldlt().solve(Atb);
  }
  // Weighted Gauss-Newton on R = R0 exp([d]x), t, with residual r = v_r - R^T (v_b + w x t).
  auto residual = [&](std::size_t k, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
    return Eigen::Vector3d(vr[k] - R.transpose() * (vb[k] + wb[k].cross(t)));
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (int it = 0; it < c.iterations; ++it) {
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      for (std::size_t k = 0; k < vr.size(); ++k) {
        if (!keep[k]) continue;
        const Eigen::Vector3d u = vb[k] + wb[k].cross(f.t);
        const Eigen::Vector3d r = residual(k, f.R, f.t);
        Eigen::Matrix<double, 3, 6> J;
        // R^T u with R = R0 exp([d]x): d/dd of exp(-[d]x) R0^T u = [R0^T u]x
        J.leftCols<3>() = -skew(f.R.transpose() * u);
        J.rightCols<3>() = -f.R.transpose() * skew(wb[k]);  // d(-R^T (w x t))/dt = -R^T [w]x
        H += J.transpose() * info[k] * J;
        g += J.transpose() * info[k] * r;
      }
      const Eigen::Matrix<double, 6, 1> dx = -(H + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(g);
      f.R = f.R * Eigen::AngleAxisd(dx.head<3>().norm(), dx.head<3>().norm() > 0
                                                             ? Eigen::Vector3d(dx.head<3>().normalized())
                                                             : Eigen::Vector3d::UnitX())
                      .toRotationMatrix();
      f.t += dx.tail<3>();
      f.H = H;
      if (dx.norm() < 1e-10) break;
    }
    // Reject 3-sigma outliers (RANSAC failures) once, then refit.
    if (pass == 0) {
      for (std::size_t k = 0; k < vr.size(); ++k) {
        const Eigen::Vector3d r = residual(k, f.R, f.t);
        keep[k] = r.dot(info[k] * r) < 3.0 * 3.0 * 3.0 ? 1 : 0;  // chi2 with 3 dof, about 3 sigma
      }
    }
  }
  f.cost = 0.0;
  f.used = 0;
  for (std::size_t k = 0; k < vr.size(); ++k) {
    if (!keep[k]) continue;
    const Eigen::Vector3d r = residual(k, f.R, f.t);
    f.cost += r.head<2>().squaredNorm();  // horizontal residual: comparable across offsets
    f.full_cost += r.dot(info[k] * r);
    ++f.used;
  }
  return f;
}

}  // namespace

DopplerCalibResult doppler_calibration(const Dataset& ds, const Trajectory& body, const DopplerCalibConfig& c) {
  std::vector<DopplerSample> samples;
  DopplerConfig dc;
  const double v_res = ds.info.radar.radial_velocity_resolution_mps;  // 0 when the dataset does not say
  if (c.inlier_threshold_mps > 0.0)
    dc.inlier_threshold_mps = c.inlier_threshold_mps;
  else if (v_res > 0.0)
    dc.inlier_threshold_mps = std::max(0.1, 0.7 * v_res);
  for (std::size_t k = 0; k < ds.radar.size(); ++k) {
    const EgoVelocityResult ev = estimate_ego_velocity(ds.radar[k], dc, 1000 + k);
    if (!ev.valid) continue;
    Eigen::Matrix3d cov = ev.covariance + 1e-4 * Eigen::Matrix3d::Identity();
    samples.push_back({ds.radar[k].t, ev.v_radar,
                       c.covariance_weights ? Eigen::Matrix3d(cov.inverse()) : Eigen::Matrix3d::Identity()});
  }
  // Time offset: the fit whose horizontal residual per scan is smallest, refined by a parabola.
  std::vector<std::pair<double, double>> curve;
  for (double d = -c.max_offset_s; d <= c.max_offset_s + 1e-12; d += c.offset_step_s) {
    const Fit f = fit_extrinsic(samples, body, seconds_to_ns(d), c);
    curve.emplace_back(d, f.cost / std::max(1, f.used));
  }
  std::size_t best = 0;
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (curve[k].second < curve[best].second) best = k;
  const double offset = refine_extremum(curve, best, c.offset_step_s, /*maximum=*/false);
  const Fit f = fit_extrinsic(samples, body, seconds_to_ns(offset), c);
  DopplerCalibResult out;
  out.T_body_radar.linear() = f.R;
  out.T_body_radar.translation() = f.t;
  out.time_offset_s = offset;
  out.scans = f.used;
  out.residual_rms_mps = std::sqrt(f.cost / std::max(1, f.used) / 2.0);
  // Unweighted, the information is in units of the residual: scale by its variance.
  const double scale = c.covariance_weights ? 1.0 : f.full_cost / std::max(1, 3 * f.used - 6);
  const Eigen::Matrix<double, 6, 6> cov = scale * f.H.inverse();
  for (int i = 0; i < 6; ++i) out.sigma[i] = std::sqrt(std::max(0.0, cov(i, i)));
  return out;
}

}  // namespace mrio::calib
