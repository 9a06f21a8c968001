#include "estimator/scan_matcher.hpp"

// PCL's templates are instantiated in this file for a point type of ours rather than taken precompiled for
// pcl::PointXYZ from libpcl_*: those were built with OpenMP, and FLANN opens an OpenMP parallel region for
// every one-point radius search (NDT's inner loop), which costs a futex syscall each time (1.8 million in
// a 17-cell sweep, 22% of its time). Compiled here without OpenMP, the same code runs inline.
#define PCL_NO_PRECOMPILE
#include <pcl/console/print.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "estimator/geometry.hpp"

namespace mrio::detail {
/// A map or scan point: pcl::PointXYZ's layout under our own name (see the note at the includes).
struct EIGEN_ALIGN16 MapPoint {
  PCL_ADD_POINT4D;
  MapPoint() : MapPoint(0.0f, 0.0f, 0.0f) {}
  MapPoint(float px, float py, float pz) {
    x = px;
    y = py;
    z = pz;
    data[3] = 1.0f;
  }
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
}  // namespace mrio::detail

POINT_CLOUD_REGISTER_POINT_STRUCT(mrio::detail::MapPoint, (float, x, x)(float, y, y)(float, z, z))

namespace mrio {

using detail::MapPoint;
using Cloud = pcl::PointCloud<MapPoint>;

struct ScanMatcher::Impl {
  MatcherConfig config;
  using Keyframe = std::pair<Eigen::Isometry3d, std::vector<Eigen::Vector3d>>;  // pose, world points
  std::deque<Keyframe> keyframes;                                               // the window, oldest first
  std::deque<Keyframe> archive;      // keyframes that left the window, oldest first
  std::vector<std::size_t> revisit;  // indices into the archive of those in the map, nearest first
  Cloud::Ptr map{new Cloud};
  pcl::NormalDistributionsTransform<MapPoint, MapPoint> ndt;
  pcl::IterativeClosestPoint<MapPoint, MapPoint> icp;
  pcl::KdTreeFLANN<MapPoint> kdtree;
  double last_keyframe_s = -1e300;

  // The archived keyframes laid within revisit_radius_m of position, nearest first, at most
  // max_revisit_keyframes of them.
  std::vector<std::size_t> near(const Eigen::Vector3d& position) const {
    std::vector<std::pair<double, std::size_t>> d;
    const double r2 = config.revisit_radius_m * config.revisit_radius_m;
    for (std::size_t i = 0; i < archive.size(); ++i) {
      const double e = (archive[i].first.translation() - position).squaredNorm();
      if (e <= r2) d.emplace_back(e, i);
    }
    const std::size_t n = std::min(d.size(), static_cast<std::size_t>(std::max(config.max_revisit_keyframes, 0)));
    std::partial_sort(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(n), d.end());
    std::vector<std::size_t> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = d[i].second;
    return out;
  }

  void rebuild() {
    Cloud::Ptr raw(new Cloud);
    const auto add = [&](const Keyframe& kf) {
      for (const auto& p : kf.second)
        raw->push_back(MapPoint(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
    };
    for (const auto& kf : keyframes) add(kf);
    for (std::size_t i : revisit) add(archive[i]);
    map.reset(new Cloud);
    if (raw->empty()) return;
    pcl::VoxelGrid<MapPoint> vg;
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
  impl_->ndt.setMinPointPerVoxel(static_cast<unsigned>(config.ndt_min_points_per_cell));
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

Eigen::Matrix3d radar_point_covariance(const Eigen::Vector3d& p_radar, const RadarPointNoise& noise) {
  const double range = p_radar.norm();
  if (range <= 0.0) return Eigen::Matrix3d::Identity() * noise.range_sigma_m * noise.range_sigma_m;
  // Line of sight, the horizontal direction across it (azimuth) and the one completing the frame
  // (elevation): range error along the first, angle errors times range across.
  const Eigen::Vector3d u = p_radar / range;
  Eigen::Vector3d e_az = Eigen::Vector3d::UnitZ().cross(u);
  e_az = e_az.norm() > 1e-9 ? Eigen::Vector3d(e_az.normalized()) : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e_el = u.cross(e_az);
  const double s_az = range * deg_to_rad(noise.azimuth_sigma_deg);
  const double s_el = range * deg_to_rad(noise.elevation_sigma_deg);
  return noise.range_sigma_m * noise.range_sigma_m * u * u.transpose() + s_az * s_az * e_az * e_az.transpose() +
         s_el * s_el * e_el * e_el.transpose();
}

ScanMatchResult ScanMatcher::match(const std::vector<Eigen::Vector3d>& points_body, const Eigen::Isometry3d& guess,
                                   const std::vector<Eigen::Matrix3d>& point_covariances) {
  ScanMatchResult r;
  r.T_world_body = guess;
  r.points = static_cast<int>(points_body.size());
  if (!has_map() || r.points < impl_->config.min_points) return r;
  Cloud::Ptr src(new Cloud);
  for (const auto& p : points_body)
    src->push_back(MapPoint(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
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
  // Covariance by linearising the residuals at the solution: H = sum J^T W J with J = [I, -R [p]x] for a
  // body-frame rotation perturbation, Cov = H^-1 scaled by the residuals' chi^2 per degree of freedom.
  // kDistribution takes W from the local map distribution around each point plus the point's own sensor
  // noise, so directions the scene does not constrain (height along walls, the corridor axis) stay
  // uncertain; kPointToPoint is the isotropic nearest-point version.
  const MatcherConfig& c = impl_->config;
  const bool distribution = c.covariance == MatcherCovariance::kDistribution;
  const int k = distribution ? std::max(3, c.covariance_neighbours) : 1;
  const float max_d2 = static_cast<float>(distribution ? c.covariance_radius_m * c.covariance_radius_m : 1.0);
  const double floor2 = c.min_point_sigma_m * c.min_point_sigma_m;
  Matrix6d H = Matrix6d::Zero();
  double sum_sq = 0.0, chi2 = 0.0;
  int used = 0;
  std::vector<int> idx(static_cast<std::size_t>(k));
  std::vector<float> d2(static_cast<std::size_t>(k));
  const Eigen::Matrix3d R = Td.linear();
  for (std::size_t i = 0; i < points_body.size(); ++i) {
    const Eigen::Vector3d& p = points_body[i];
    const Eigen::Vector3d pw = Td * p;
    const MapPoint q(static_cast<float>(pw.x()), static_cast<float>(pw.y()), static_cast<float>(pw.z()));
    // The distribution is that of the map within the radius (the scale NDT sees), nearest first.
    const int found = distribution
                          ? impl_->kdtree.radiusSearch(q, c.covariance_radius_m, idx, d2, static_cast<unsigned int>(k))
                          : impl_->kdtree.nearestKSearch(q, 1, idx, d2);
    if (found < 1 || d2[0] > max_d2) continue;  // not a correspondence
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = Eigen::Matrix3d::Identity();
    J.rightCols<3>() = -R * skew(p);
    sum_sq += d2[0];
    if (distribution) {
      if (found < 3) continue;  // too few neighbours to describe a distribution
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
      for (int j = 0; j < found; ++j) {
        const auto& m = (*impl_->map)[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])];
        const Eigen::Vector3d v(m.x, m.y, m.z);
        mean += v;
        second += v * v.transpose();
      }
      mean /= found;
      Eigen::Matrix3d S = second / found - mean * mean.transpose() + floor2 * Eigen::Matrix3d::Identity();
      if (i < point_covariances.size()) S += R * point_covariances[i] * R.transpose();
      const Eigen::Matrix3d W = S.inverse();
      const Eigen::Vector3d res = pw - mean;
      H += J.transpose() * W * J;
      chi2 += res.dot(W * res);
    } else {
      const double s2 = i < point_covariances.size() ? point_covariances[i].trace() / 3.0 + floor2 : floor2;
      H += J.transpose() * J / s2;
      chi2 += d2[0] / s2;
    }
    ++used;
  }
  r.fitness = used ? sum_sq / used : 1e9;
  if (used >= c.min_points) {
    // Three residual components per point, six parameters; never shrink below the modelled noise.
    const double scale = std::max(1.0, chi2 / std::max(1, 3 * used - 6));
    Eigen::LDLT<Matrix6d> ldlt(H + 1e-9 * Matrix6d::Identity());
    r.covariance = scale * ldlt.solve(Matrix6d::Identity());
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
  const bool revisits = impl_->config.revisit_radius_m > 0.0;
  while (static_cast<int>(kfs.size()) > impl_->config.max_keyframes) {
    if (revisits) impl_->archive.push_back(std::move(kfs.front()));
    kfs.pop_front();
  }
  auto& archive = impl_->archive;
  while (static_cast<int>(archive.size()) > std::max(impl_->config.max_archived_keyframes, 0)) archive.pop_front();
  impl_->revisit = revisits ? impl_->near(T_world_body.translation()) : std::vector<std::size_t>{};
  impl_->rebuild();
  return true;
}

}  // namespace mrio
