#include "estimator/scan_matcher.hpp"

#include <pcl/console/print.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <cmath>
#include <deque>

#include "estimator/geometry.hpp"

namespace mrio {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

struct ScanMatcher::Impl {
  MatcherConfig config;
  std::deque<std::pair<Eigen::Isometry3d, std::vector<Eigen::Vector3d>>> keyframes;  // pose, world points
  Cloud::Ptr map{new Cloud};
  pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  pcl::KdTreeFLANN<pcl::PointXYZ> kdtree;
  double last_keyframe_s = -1e300;

  void rebuild() {
    Cloud::Ptr raw(new Cloud);
    for (const auto& kf : keyframes) {
      for (const auto& p : kf.second)
        raw->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
    }
    map.reset(new Cloud);
    if (raw->empty()) return;
    pcl::VoxelGrid<pcl::PointXYZ> vg;
    vg.setInputCloud(raw);
    const float leaf = static_cast<float>(config.map_voxel_m);
    vg.setLeafSize(leaf, leaf, leaf);
    vg.filter(*map);
    // The target's voxelisation (the costly part of NDT) happens here, once per keyframe, not per frame.
    if (config.type == MatcherType::kNdt) {
      ndt.setInputTarget(map);
    } else {
      icp.setInputTarget(map);
    }
    kdtree.setInputCloud(map);
  }
};

ScanMatcher::ScanMatcher(const MatcherConfig& config) : impl_(std::make_unique<Impl>()) {
  // A library must not print: outcomes come back in ScanMatchResult (PCL warns on every sparse grid).
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  impl_->config = config;
  impl_->ndt.setResolution(static_cast<float>(config.ndt_resolution_m));
  impl_->ndt.setStepSize(config.ndt_step_size_m);
  impl_->ndt.setTransformationEpsilon(config.transformation_epsilon);
  impl_->ndt.setMaximumIterations(config.max_iterations);
  impl_->icp.setMaxCorrespondenceDistance(config.icp_max_correspondence_m);
  impl_->icp.setMaximumIterations(config.max_iterations);
  impl_->icp.setTransformationEpsilon(1e-6);
}

ScanMatcher::~ScanMatcher() = default;

bool ScanMatcher::has_map() const {
  return !impl_->map->empty();
}
std::size_t ScanMatcher::map_size() const {
  return impl_->map->size();
}

std::vector<Eigen::Vector3d> ScanMatcher::map_points() const {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : *impl_->map) out.emplace_back(p.x, p.y, p.z);
  return out;
}

ScanMatchResult ScanMatcher::match(const std::vector<Eigen::Vector3d>& points_body, const Eigen::Isometry3d& guess) {
  ScanMatchResult r;
  r.T_world_body = guess;
  r.points = static_cast<int>(points_body.size());
  if (!has_map() || r.points < impl_->config.min_points) return r;
  Cloud::Ptr src(new Cloud);
  for (const auto& p : points_body)
    src->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  Cloud aligned;
  const Eigen::Matrix4f g = guess.matrix().cast<float>();
  Eigen::Matrix4f T;
  if (impl_->config.type == MatcherType::kNdt) {
    impl_->ndt.setInputSource(src);
    impl_->ndt.align(aligned, g);
    r.converged = impl_->ndt.hasConverged();
    r.iterations = impl_->ndt.getFinalNumIteration();
    T = impl_->ndt.getFinalTransformation();
  } else {
    impl_->icp.setInputSource(src);
    impl_->icp.align(aligned, g);
    r.converged = impl_->icp.hasConverged();
    r.iterations = impl_->config.max_iterations;
    T = impl_->icp.getFinalTransformation();
  }
  if (!T.allFinite()) {
    r.converged = false;
    return r;
  }
  Eigen::Isometry3d Td = Eigen::Isometry3d::Identity();
  Td.linear() = project_to_so3(T.topLeftCorner<3, 3>().cast<double>());
  Td.translation() = T.topRightCorner<3, 1>().cast<double>();
  r.T_world_body = Td;
  // Covariance by linearising point-to-point residuals against the nearest map points (a Censi-style
  // estimate): H = sum J^T J with J = [I, -R [p]x] for a body-frame rotation perturbation; Cov = s^2 H^-1.
  Matrix6d H = Matrix6d::Zero();
  double sum_sq = 0.0;
  int used = 0;
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  const Eigen::Matrix3d R = Td.linear();
  for (const auto& p : points_body) {
    const Eigen::Vector3d pw = Td * p;
    if (impl_->kdtree.nearestKSearch(
            pcl::PointXYZ(static_cast<float>(pw.x()), static_cast<float>(pw.y()), static_cast<float>(pw.z())), 1, idx,
            d2) < 1)
      continue;
    if (d2[0] > 1.0f) continue;  // not a correspondence
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = Eigen::Matrix3d::Identity();
    J.rightCols<3>() = -R * skew(p);
    H += J.transpose() * J;
    sum_sq += d2[0];
    ++used;
  }
  r.fitness = used ? sum_sq / used : 1e9;
  const double s2 = std::max(r.fitness, impl_->config.min_point_sigma_m * impl_->config.min_point_sigma_m);
  if (used >= impl_->config.min_points) {
    Eigen::LDLT<Matrix6d> ldlt(H + 1e-6 * Matrix6d::Identity());
    r.covariance = s2 * ldlt.solve(Matrix6d::Identity());
    r.covariance = 0.5 * (r.covariance + r.covariance.transpose());
  } else {
    r.converged = false;
  }
  return r;
}

bool ScanMatcher::maybe_add_keyframe(const std::vector<Eigen::Vector3d>& points_body,
                                     const Eigen::Isometry3d& T_world_body, double t_s) {
  auto& kfs = impl_->keyframes;
  if (!kfs.empty()) {
    const Eigen::Isometry3d d = kfs.back().first.inverse() * T_world_body;
    if (d.translation().norm() < impl_->config.keyframe_distance_m &&
        rad_to_deg(rotation_angle(d.linear())) < impl_->config.keyframe_angle_deg &&
        t_s - impl_->last_keyframe_s < impl_->config.keyframe_interval_s && has_map())
      return false;
  }
  impl_->last_keyframe_s = t_s;
  if (points_body.empty()) return false;
  std::vector<Eigen::Vector3d> world;
  world.reserve(points_body.size());
  for (const auto& p : points_body) world.push_back(T_world_body * p);
  kfs.emplace_back(T_world_body, std::move(world));
  while (static_cast<int>(kfs.size()) > impl_->config.max_keyframes) kfs.pop_front();
  impl_->rebuild();
  return true;
}

}  // namespace mrio
