#include "estimator/doppler.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace mrio {

namespace {

// Least squares v = argmin sum (v_r + u . v)^2 over the given points.
bool solve(const std::vector<Eigen::Vector3d>& u, const std::vector<double>& vr, const int* idx, std::size_t m,
           Eigen::Vector3d& v, Eigen::Matrix3d& AtA) {
  AtA.setZero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (const int* p = idx; p != idx + m; ++p) {
    const int i = *p;
    const Eigen::Vector3d a = -u[static_cast<std::size_t>(i)];
    AtA += a * a.transpose();
    Atb += a * vr[static_cast<std::size_t>(i)];
  }
  Eigen::LDLT<Eigen::Matrix3d> ldlt(AtA);
  if (ldlt.info() != Eigen::Success || std::fabs(AtA.determinant()) < 1e-9) return false;
  v = ldlt.solve(Atb);
  return v.allFinite();
}

// One point's rounding likelihood L = P(a < z < c) for z ~ N(0, 1), a = (e - bin/2) / sigma, c = (e + bin/2) /
// sigma, from the nearer tail (no cancellation), plus `outlier` (a point the rounding does not explain: an
// inlier of the RANSAC's wider threshold that is no static return, which would otherwise pull by 1 / sigma^2),
// and the first two derivatives of -log(L + outlier) in e, the second kept >= 0 (a Gauss-Newton curvature).
struct IntervalTerm {
  double nll, d1, d2;
};
IntervalTerm interval_term(double e, double half_bin, double sigma, double outlier) {
  const double a = (e - half_bin) / sigma, c = (e + half_bin) / sigma;
  const auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI); };
  const auto upper = [](double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); };  // P(Z > z)
  const double L = std::max(e >= 0.0 ? upper(a) - upper(c) : upper(-c) - upper(-a), 0.0) + outlier;
  if (!(L > 0.0)) return {745.0, 0.0, 0.0};                                  // exp(-745) underflows: no pull
  const double g = (phi(c) - phi(a)) / (sigma * L);                          // d log L / de
  const double h = (a * phi(a) - c * phi(c)) / (sigma * sigma * L) - g * g;  // d2 log L / de2
  return {-std::log(L), -g, std::max(-h, 0.0)};
}

}  // namespace

Eigen::Vector3d refine_quantised(const std::vector<Eigen::Vector3d>& u, const std::vector<double>& vr,
                                 const std::vector<int>& idx, double bin, double sigma, const Eigen::Vector3d& v0,
                                 double outlier) {
  // The negative log-likelihood at v with its gradient and (Gauss-Newton) curvature, in one pass over the points:
  // a candidate the step accepts is where the next step starts.
  struct Eval {
    double f = 0.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  };
  const auto eval = [&](const Eigen::Vector3d& v) {
    Eval e;
    for (int i : idx) {
      const Eigen::Vector3d& ui = u[static_cast<std::size_t>(i)];
      const IntervalTerm t = interval_term(vr[static_cast<std::size_t>(i)] + ui.dot(v), 0.5 * bin, sigma, outlier);
      e.f += t.nll;
      e.g += t.d1 * ui;
      e.H += t.d2 * ui * ui.transpose();
    }
    return e;
  };
  Eigen::Vector3d v = v0;
  Eval at = eval(v);
  double lambda = 1e-3;
  for (int it = 0; it < 30; ++it) {
    bool stepped = false;
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();
    while (lambda < 1e8) {
      dv = -(at.H + lambda * Eigen::Matrix3d::Identity()).ldlt().solve(at.g);
      const Eval next = eval(v + dv);
      if (dv.allFinite() && next.f <= at.f) {
        v += dv;
        at = next;
        lambda = std::max(lambda * 0.1, 1e-9);
        stepped = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!stepped || dv.norm() < 1e-7) break;
  }
  return v;
}

EgoVelocityResult estimate_ego_velocity(const RadarScan& scan, const DopplerConfig& c, std::uint64_t seed) {
  EgoVelocityResult out;
  std::vector<Eigen::Vector3d> u;
  std::vector<double> vr;
  for (const auto& d : scan.detections) {
    if (d.snr_db < c.min_snr_db || !d.p_radar.allFinite() || !std::isfinite(d.doppler_mps)) continue;
    const double r = d.p_radar.norm();
    if (r < 0.1) continue;
    u.push_back(d.p_radar / r);
    vr.push_back(d.doppler_mps);
  }
  const int n = static_cast<int>(u.size());
  if (n < c.min_inliers) return out;
  // A small portable LCG keeps the draws identical everywhere.
  std::uint64_t state = seed * 6364136223846793005ULL + 1442695040888963407ULL;
  auto next = [&state](int m) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>((state >> 33) % static_cast<std::uint64_t>(m));
  };
  // Each draw's inliers are counted; only a draw with more than the best so far lists them (no allocation a draw).
  std::vector<int> best;
  auto inlier = [&](int i, const Eigen::Vector3d& v) {
    return std::fabs(vr[static_cast<std::size_t>(i)] + u[static_cast<std::size_t>(i)].dot(v)) < c.inlier_threshold_mps;
  };
  for (int it = 0; it < c.iterations; ++it) {
    const int a = next(n), b = next(n), d = next(n);
    if (a == b || b == d || a == d) continue;
    Eigen::Vector3d v;
    Eigen::Matrix3d AtA;
    const int draw[3] = {a, b, d};
    if (!solve(u, vr, draw, 3, v, AtA)) continue;
    std::size_t count = 0;
    for (int i = 0; i < n; ++i) count += inlier(i, v) ? 1 : 0;
    if (count <= best.size()) continue;
    best.clear();
    for (int i = 0; i < n; ++i)
      if (inlier(i, v)) best.push_back(i);
  }
  if (static_cast<int>(best.size()) < c.min_inliers) return out;
  Eigen::Vector3d v;
  Eigen::Matrix3d AtA;
  if (!solve(u, vr, best.data(), best.size(), v, AtA)) return out;
  if (c.bin_mps > 0.0 && c.quantised_sigma_mps > 0.0)
    v = refine_quantised(u, vr, best, c.bin_mps, c.quantised_sigma_mps, v, c.quantised_outlier);
  double ss = 0.0;
  for (int i : best) {
    const double e = vr[static_cast<std::size_t>(i)] + u[static_cast<std::size_t>(i)].dot(v);
    ss += e * e;
  }
  const double dof = std::max(1.0, static_cast<double>(best.size()) - 3.0);
  const double s2 = std::max(ss / dof, c.sigma_floor_mps * c.sigma_floor_mps);
  out.valid = true;
  out.v_radar = v;
  out.covariance = s2 * AtA.inverse();
  out.inliers = static_cast<int>(best.size());
  out.bin_mps = c.bin_mps;
  if (c.bin_mps > 0.0) {
    std::vector<long> bins;
    for (int i : best) bins.push_back(std::lround(vr[static_cast<std::size_t>(i)] / c.bin_mps));
    std::sort(bins.begin(), bins.end());
    out.distinct_bins = static_cast<int>(std::unique(bins.begin(), bins.end()) - bins.begin());
  }
  return out;
}

void DopplerBinTracker::add(const RadarScan& scan) {
  if (given_up_) return;
  const auto whole_of = [](double v, double bin) { return std::abs(v / bin - std::round(v / bin)) < 0.01; };
  for (const auto& d : scan.detections) {
    const double a = std::abs(d.doppler_mps);
    if (!(a > 1e-9) || !std::isfinite(a) || !values_.insert(a).second) continue;
    if (values_.size() > kMaxValues) {  // a quantised stream has a few dozen values: this one is not
      given_up_ = true;
      values_.clear();
      return;
    }
    if (a == *values_.begin()) {  // a new smallest: count again what is no whole multiple of it
      off_ = static_cast<std::size_t>(
          std::count_if(values_.begin(), values_.end(), [a, &whole_of](double v) { return !whole_of(v, a); }));
    } else if (!whole_of(a, *values_.begin())) {
      ++off_;
    }
  }
}

double DopplerBinTracker::bin_mps() const {
  return !given_up_ && !values_.empty() && off_ == 0 ? *values_.begin() : std::numeric_limits<double>::quiet_NaN();
}

DopplerConfig with_quantisation_floor(const DopplerConfig& config, const DopplerBinTracker& tracker) {
  DopplerConfig c = config;
  const double bin = config.bin_mps > 0.0 ? config.bin_mps : tracker.bin_mps();
  if (config.floor_from_bin && bin > 0.0) c.sigma_floor_mps = bin / std::sqrt(12.0);
  c.bin_mps = bin > 0.0 ? bin : 0.0;
  return c;
}

}  // namespace mrio
