#include "estimator/association.hpp"

#include <cmath>

#include "estimator/hungarian.hpp"

namespace mrio {

AssociationConfig AssociationConfig::with_gates_widened(double k) const {
  AssociationConfig c = *this;
  c.max_value_m2 *= k * k;
  c.max_lateral_m2 *= k * k;
  c.forward_margin_m *= k;
  return c;
}

AssociationResult associate_scans(const RadarScan& previous, const RadarScan& current, const AssociationConfig& c,
                                  const Eigen::Isometry3d& T_curr_prev) {
  AssociationResult out;
  const int n = static_cast<int>(previous.detections.size()), m = static_cast<int>(current.detections.size());
  if (n == 0 || m == 0) return out;
  Eigen::MatrixXd score = Eigen::MatrixXd::Zero(n, m);
  for (int i = 0; i < n; ++i) {
    const RadarDetection& a = previous.detections[static_cast<std::size_t>(i)];
    if (a.snr_db < c.min_intensity_db || !a.p_radar.allFinite()) continue;
    const Eigen::Vector3d pa = c.use_predicted_motion ? Eigen::Vector3d(T_curr_prev * a.p_radar) : a.p_radar;
    for (int j = 0; j < m; ++j) {
      const RadarDetection& b = current.detections[static_cast<std::size_t>(j)];
      if (b.snr_db < c.min_intensity_db || !b.p_radar.allFinite()) continue;
      const Eigen::Vector3d d = b.p_radar - pa;
      const double dst = d.squaredNorm();
      if (dst > c.max_value_m2) continue;
      // A static point ahead of a forward-moving radar comes closer: x must not grow. With the predicted
      // motion applied the residual has no expected sign, so the gate only bounds it by the margin.
      if (c.forward_only && (c.use_predicted_motion ? std::fabs(d.x()) : d.x()) > c.forward_margin_m) continue;
      if (d.y() * d.y() > c.max_lateral_m2) continue;
      score(i, j) = 1.0 / (1.0 + dst);
      ++out.gated_pairs;
    }
  }
  if (out.gated_pairs == 0) return out;
  const std::vector<int> assignment = solve_assignment_max(score);
  for (int i = 0; i < n; ++i) {
    const int j = assignment[static_cast<std::size_t>(i)];
    if (j < 0) continue;
    const double s = score(i, j);
    if (s > c.d_tau) out.matches.push_back({i, j, s});
  }
  return out;
}

}  // namespace mrio
