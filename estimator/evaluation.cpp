#include "estimator/evaluation.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "estimator/error.hpp"
#include "estimator/geometry.hpp"

namespace mrio {

std::string_view to_string(Alignment a) {
  switch (a) {
    case Alignment::kNone: return "none";
    case Alignment::kOrigin: return "origin";
    case Alignment::kOriginYaw: return "origin-yaw";
    case Alignment::kSE3: return "se3";
    case Alignment::kSim3: return "sim3";
  }
  return "unknown";
}

std::optional<Alignment> parse_alignment(std::string_view name) {
  for (Alignment a : {Alignment::kNone, Alignment::kOrigin, Alignment::kOriginYaw, Alignment::kSE3, Alignment::kSim3}) {
    if (name == to_string(a)) return a;
  }
  return std::nullopt;
}

double best_yaw(const Eigen::Matrix3d& C) {
  // trace(Rz(theta) C) = cos(theta) (C00 + C11) + sin(theta) (C01 - C10) + C22.
  return std::atan2(C(0, 1) - C(1, 0), C(0, 0) + C(1, 1));
}

ErrorStats compute_stats(std::vector<double> v) {
  ErrorStats s;
  s.count = v.size();
  if (v.empty()) return s;
  const double n = static_cast<double>(v.size());
  double sum = 0.0, sum_sq = 0.0;
  for (double e : v) {
    sum += e;
    sum_sq += e * e;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  double var = 0.0;
  for (double e : v) var += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(var / n);  // population std, as numpy's default and evo
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const std::size_t m = v.size() / 2;
  s.median = (v.size() % 2 == 1) ? v[m] : 0.5 * (v[m - 1] + v[m]);
  return s;
}

AlignmentResult umeyama_alignment(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& y, bool with_scale) {
  if (x.cols() != y.cols()) throw Error("umeyama_alignment: point sets differ in size");
  if (x.cols() < 3) throw Error("umeyama_alignment: need at least 3 point pairs, got " + std::to_string(x.cols()));
  const double n = static_cast<double>(x.cols());
  const Eigen::Vector3d mean_x = x.rowwise().mean();
  const Eigen::Vector3d mean_y = y.rowwise().mean();
  const Eigen::Matrix3Xd xc = x.colwise() - mean_x;
  const Eigen::Matrix3Xd yc = y.colwise() - mean_y;
  const double sigma_x = xc.squaredNorm() / n;
  const Eigen::Matrix3d cov = yc * xc.transpose() / n;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  // Umeyama eq. (39): reflect the smallest axis when U V^T would be a reflection.
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  AlignmentResult r;
  r.R = svd.matrixU() * S * svd.matrixV().transpose();
  if (with_scale) {
    if (sigma_x <= 0.0) throw Error("umeyama_alignment: source points all coincide, scale undefined");
    r.scale = (svd.singularValues().asDiagonal() * S).trace() / sigma_x;
  }
  r.t = mean_y - r.scale * r.R * mean_x;
  return r;
}

std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& reference, const Trajectory& estimate,
                                                           TimeNs max_dt) {
  // evo's associate_trajectories: the estimate is the second trajectory; if it is strictly longer, every
  // reference pose looks for its nearest estimate pose, else every estimate pose for its nearest reference pose.
  // Ties go to the earlier pose (numpy argmin).
  const bool est_longer = estimate.size() > reference.size();
  const Trajectory& shorter = est_longer ? reference : estimate;
  const Trajectory& longer = est_longer ? estimate : reference;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const TimeNs t = shorter[i].t;
    auto it =
        std::lower_bound(longer.begin(), longer.end(), t, [](const StampedPose& p, TimeNs time) { return p.t < time; });
    std::size_t best = longer.size();
    TimeNs best_dt = 0;
    if (it != longer.begin()) {
      best = static_cast<std::size_t>(it - longer.begin()) - 1;
      best_dt = t - longer[best].t;
    }
    if (it != longer.end()) {
      const TimeNs dt = it->t - t;
      if (best == longer.size() || dt < best_dt) {
        best = static_cast<std::size_t>(it - longer.begin());
        best_dt = dt;
      }
    }
    if (best == longer.size() || best_dt > max_dt) continue;
    if (est_longer) {
      pairs.emplace_back(i, best);
    } else {
      pairs.emplace_back(best, i);
    }
  }
  return pairs;
}

AlignedPairs align_pairs(const Trajectory& reference, const Trajectory& estimate, const EvalConfig& config) {
  const auto pairs = associate(reference, estimate, config.max_dt);
  if (pairs.empty()) {
    throw Error("evaluation: no estimate pose within " + format_seconds(config.max_dt) +
                " s of a reference pose (reference " + std::to_string(reference.size()) + " poses, estimate " +
                std::to_string(estimate.size()) + " poses)");
  }
  AlignedPairs out;
  out.T_world_ref.reserve(pairs.size());
  out.T_world_est.reserve(pairs.size());
  for (const auto& [ri, ei] : pairs) {
    out.T_world_ref.push_back(reference[ri].T_world_body());
    out.T_world_est.push_back(estimate[ei].T_world_body());
    out.times.push_back(reference[ri].t);
    out.estimate_times.push_back(estimate[ei].t);
  }
  AlignmentResult& a = out.alignment;
  switch (config.alignment) {
    case Alignment::kNone: break;
    case Alignment::kOrigin: {
      const Eigen::Isometry3d T = out.T_world_ref.front() * out.T_world_est.front().inverse();
      a.R = T.linear();
      a.t = T.translation();
      break;
    }
    case Alignment::kOriginYaw: {
      const Eigen::Matrix3d C = out.T_world_est.front().linear() * out.T_world_ref.front().linear().transpose();
      a.R = Eigen::AngleAxisd(best_yaw(C), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      a.t = out.T_world_ref.front().translation() - a.R * out.T_world_est.front().translation();
      break;
    }
    case Alignment::kSE3:
    case Alignment::kSim3: {
      Eigen::Matrix3Xd x(3, pairs.size()), y(3, pairs.size());
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        x.col(k) = out.T_world_est[k].translation();
        y.col(k) = out.T_world_ref[k].translation();
      }
      a = umeyama_alignment(x, y, config.alignment == Alignment::kSim3);
      break;
    }
  }
  for (auto& T : out.T_world_est) {
    Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
    moved.linear() = a.R * T.linear();
    moved.translation() = a.scale * (a.R * T.translation()) + a.t;
    T = moved;
  }
  return out;
}

RpeResult relative_error(const std::vector<Eigen::Isometry3d>& T_world_ref,
                         const std::vector<Eigen::Isometry3d>& T_world_est, double segment_m) {
  RpeResult r;
  r.segment_m = segment_m;
  const std::size_t n = T_world_ref.size();
  std::vector<double> dist(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    dist[i] = dist[i - 1] + (T_world_ref[i].translation() - T_world_ref[i - 1].translation()).norm();
  }
  std::vector<double> trans, rot;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (j < i) j = i;
    while (j < n && dist[j] - dist[i] < segment_m) ++j;
    if (j >= n) break;
    const Eigen::Isometry3d d_ref = T_world_ref[i].inverse() * T_world_ref[j];
    const Eigen::Isometry3d d_est = T_world_est[i].inverse() * T_world_est[j];
    const Eigen::Isometry3d E = d_ref.inverse() * d_est;
    trans.push_back(100.0 * E.translation().norm() / segment_m);
    rot.push_back(rad_to_deg(rotation_angle(E.linear())) / segment_m);
  }
  r.trans_pct = compute_stats(std::move(trans));
  r.rot_deg_per_m = compute_stats(std::move(rot));
  return r;
}

EvalResult evaluate(const Trajectory& reference, const Trajectory& estimate, const EvalConfig& config) {
  return evaluate_pairs(align_pairs(reference, estimate, config), reference.size(), estimate.size(), config);
}

EvalResult evaluate_pairs(const AlignedPairs& ap, std::size_t reference_poses, std::size_t estimate_poses,
                          const EvalConfig& config) {
  EvalResult r;
  r.reference_poses = reference_poses;
  r.estimate_poses = estimate_poses;
  r.matched = ap.times.size();
  r.alignment = config.alignment;
  r.max_dt = config.max_dt;
  r.T_ref_est = ap.alignment;
  r.times = ap.times;
  r.trans_errors_m.reserve(r.matched);
  r.rot_errors_deg.reserve(r.matched);
  std::vector<double> vertical_m;
  vertical_m.reserve(r.matched);
  for (std::size_t k = 0; k < r.matched; ++k) {
    const Eigen::Vector3d dp = ap.T_world_est[k].translation() - ap.T_world_ref[k].translation();
    r.trans_errors_m.push_back(dp.norm());
    vertical_m.push_back(std::abs(dp.z()));
    r.rot_errors_deg.push_back(
        rad_to_deg(rotation_angle(ap.T_world_ref[k].linear().transpose() * ap.T_world_est[k].linear())));
    if (k > 0) r.reference_length_m += (ap.T_world_ref[k].translation() - ap.T_world_ref[k - 1].translation()).norm();
  }
  r.ate_trans_m = compute_stats(r.trans_errors_m);
  r.ate_rot_deg = compute_stats(r.rot_errors_deg);
  r.ate_vertical_m = compute_stats(std::move(vertical_m));
  for (double seg : config.rpe_segments_m) {
    if (!(seg > 0.0)) throw Error("evaluation: RPE segment length must be positive, got " + std::to_string(seg));
    r.rpe.push_back(relative_error(ap.T_world_ref, ap.T_world_est, seg));
  }
  return r;
}

}  // namespace mrio
