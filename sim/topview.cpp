#include "sim/topview.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "estimator/error.hpp"

namespace mrio::sim {

void write_topview_png(const std::string& path, const Scene& scene, const Dataset& ds, const std::vector<int>& frames) {
  const int W = 1000, H = 800, margin = 60;
  // Bounds: the scene, grown to hold every drawn detection (ghosts lie behind walls).
  Eigen::Vector2d lo = scene.bounds_min.head<2>() - Eigen::Vector2d(0.5, 0.5);
  Eigen::Vector2d hi = scene.bounds_max.head<2>() + Eigen::Vector2d(0.5, 0.5);
  for (int f : frames) {
    if (f < 0 || f >= static_cast<int>(ds.radar.size()) || !ds.groundtruth) continue;
    const auto pose = ds.groundtruth->interpolate(ds.radar[static_cast<std::size_t>(f)].t);
    if (!pose) continue;
    const Eigen::Isometry3d T_wr = pose->T_world_body() * ds.info.rig.T_body_radar;
    for (const auto& d : ds.radar[static_cast<std::size_t>(f)].detections) {
      const Eigen::Vector2d p = (T_wr * d.p_radar).head<2>();
      lo = lo.cwiseMin(p - Eigen::Vector2d(0.3, 0.3));
      hi = hi.cwiseMax(p + Eigen::Vector2d(0.3, 0.3));
    }
  }
  const double scale = std::min((W - 2 * margin) / (hi.x() - lo.x()), (H - 2 * margin - 40) / (hi.y() - lo.y()));
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(margin + (x - lo.x()) * scale)),
                     static_cast<int>(std::lround(H - margin - (y - lo.y()) * scale)));
  };
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  // Scene: edges of every non-horizontal triangle that reaches below 2 m, projected down.
  for (std::size_t i = 0; i < scene.triangles.size(); ++i) {
    const auto& t = scene.triangles[i];
    const Eigen::Vector3f a = scene.vertices[t[0]], b = scene.vertices[t[1]], c = scene.vertices[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-9f || std::fabs(n.normalized().z()) > 0.9f) continue;
    if (std::min({a.z(), b.z(), c.z()}) > 2.0f) continue;
    const Eigen::Vector3f* v[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      cv::line(img, px(v[k]->x(), v[k]->y()), px(v[(k + 1) % 3]->x(), v[(k + 1) % 3]->y()), cv::Scalar(150, 150, 150),
               1, cv::LINE_AA);
    }
  }
  // Grid every metre.
  for (double x = std::ceil(lo.x()); x <= hi.x(); x += 1.0)
    cv::line(img, px(x, lo.y()), px(x, hi.y()), cv::Scalar(235, 235, 235), 1);
  for (double y = std::ceil(lo.y()); y <= hi.y(); y += 1.0)
    cv::line(img, px(lo.x(), y), px(hi.x(), y), cv::Scalar(235, 235, 235), 1);
  if (ds.groundtruth) {
    for (std::size_t i = 1; i < ds.groundtruth->size(); ++i) {
      const auto& p0 = (*ds.groundtruth)[i - 1].p_world;
      const auto& p1 = (*ds.groundtruth)[i].p_world;
      cv::line(img, px(p0.x(), p0.y()), px(p1.x(), p1.y()), cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
    }
  }
  const cv::Scalar colours[4] = {cv::Scalar(40, 160, 40), cv::Scalar(40, 40, 220), cv::Scalar(0, 140, 255),
                                 cv::Scalar(200, 90, 20)};  // direct green, multipath red, sidelobe orange, noise blue
  for (int f : frames) {
    if (f < 0 || f >= static_cast<int>(ds.radar.size()) || !ds.groundtruth) continue;
    const RadarScan& scan = ds.radar[static_cast<std::size_t>(f)];
    const auto pose = ds.groundtruth->interpolate(scan.t);
    if (!pose) continue;
    const Eigen::Isometry3d T_wr = pose->T_world_body() * ds.info.rig.T_body_radar;
    const Eigen::Vector3d o = T_wr.translation();
    cv::circle(img, px(o.x(), o.y()), 5, cv::Scalar(0, 0, 0), cv::FILLED);
    for (const auto& d : scan.detections) {
      const Eigen::Vector3d p = T_wr * d.p_radar;
      const int kind = d.truth ? static_cast<int>(d.truth->source) : 0;
      cv::circle(img, px(p.x(), p.y()), 3, colours[kind], cv::FILLED, cv::LINE_AA);
    }
  }
  const char* names[4] = {"direct", "multipath", "sidelobe", "noise"};
  for (int k = 0; k < 4; ++k) {
    const cv::Point at(margin + k * 150, 30);
    cv::circle(img, at, 6, colours[k], cv::FILLED, cv::LINE_AA);
    cv::putText(img, names[k], at + cv::Point(12, 6), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  cv::putText(img, scene.name + ": top view, 1 m grid, black line = ground truth, black dots = radar",
              cv::Point(margin, 58), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, "x [m]", cv::Point(W / 2, H - 15), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(img, "y [m]", cv::Point(8, H / 2), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (double x = std::ceil(lo.x()); x <= hi.x(); x += 2.0)
    cv::putText(img, std::to_string(static_cast<int>(x)), px(x, lo.y()) + cv::Point(-5, 18), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  for (double y = std::ceil(lo.y()); y <= hi.y(); y += 2.0)
    cv::putText(img, std::to_string(static_cast<int>(y)), px(lo.x(), y) + cv::Point(-25, 5), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  if (!cv::imwrite(path, img)) throw Error(path + ": cannot write PNG");
}

}  // namespace mrio::sim
