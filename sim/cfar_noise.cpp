#include "sim/cfar_noise.hpp"

#include <algorithm>
#include <cmath>

#include "estimator/error.hpp"

namespace mrio::sim {

namespace {

constexpr double kLn10 = 2.302585092994046;
constexpr double kEulerGamma = 0.5772156649015329;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDbPerNat = 10.0 / kLn10;  // 10 log10 E = kDbPerNat ln E

}  // namespace

double digamma(double x) {
  double acc = 0.0;
  for (; x < 12.0; x += 1.0) acc -= 1.0 / x;
  const double r = 1.0 / x, r2 = r * r;
  return acc + std::log(x) - 0.5 * r -
         r2 * (1.0 / 12 - r2 * (1.0 / 120 - r2 * (1.0 / 252 - r2 * (1.0 / 240 - r2 / 132))));
}

double trigamma(double x) {
  double acc = 0.0;
  for (; x < 12.0; x += 1.0) acc += 1.0 / (x * x);
  const double r = 1.0 / x, r2 = r * r;
  return acc + r + 0.5 * r2 + r * r2 * (1.0 / 6 - r2 * (1.0 / 30 - r2 * (1.0 / 42 - r2 / 30)));
}

NoiseDetectionValue::NoiseDetectionValue(int antennas) : n_(antennas) {
  if (antennas < 1) throw Error("noise detection value: needs at least one antenna");
}

double NoiseDetectionValue::mean_db() { return -kDbPerNat * kEulerGamma; }

double NoiseDetectionValue::sd_db() const { return kDbPerNat * std::sqrt(kPi * kPi / 6.0 / n_); }

double NoiseDetectionValue::exceedance(double t_db) const {
  // D > t  <=>  S = sum ln E_i > s.
  const double n = n_;
  const double s = t_db * n / kDbPerNat;
  // The saddle point: K'(theta) = n psi(1 + theta) = s, with psi increasing on (-1, inf).
  const double target = s / n;
  // Safeguarded Newton: a step leaving the bracket falls back to bisection.
  double lo = -1.0, hi = 1.0;
  while (digamma(1.0 + hi) < target) hi *= 2.0;
  double theta = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double f = digamma(1.0 + theta) - target;
    if (f < 0) lo = theta;
    else hi = theta;
    double next = theta - f / trigamma(1.0 + theta);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::fabs(next - theta) < 1e-14 * std::max(1.0, std::fabs(theta));
    theta = next;
    if (done) break;
  }
  const double k2 = n * trigamma(1.0 + theta);
  if (std::fabs(theta) < 1e-5) {
    // At the mean the formula is 0/0: the first Edgeworth term, with psi''(1) = -2 zeta(3).
    const double k2m = n * trigamma(1.0), k3m = n * -2.4041138063191885;
    const double z = (s - n * digamma(1.0)) / std::sqrt(k2m);
    return 0.5 * std::erfc(z / std::sqrt(2.0)) + k3m / (6.0 * std::pow(k2m, 1.5)) * (z * z - 1.0) *
                                                    std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
  }
  const double K = n * std::lgamma(1.0 + theta);
  const double w = (theta > 0 ? 1.0 : -1.0) * std::sqrt(std::max(0.0, 2.0 * (theta * s - K)));
  const double u = theta * std::sqrt(k2);
  const double phi = std::exp(-0.5 * w * w) / std::sqrt(2.0 * kPi);
  const double p = 0.5 * std::erfc(w / std::sqrt(2.0)) + phi * (1.0 / u - 1.0 / w);
  return std::clamp(p, 0.0, 1.0);
}

double NoiseDetectionValue::quantile_above(double t0_db, double u) const {
  const double p0 = exceedance(t0_db);
  if (!(p0 > 0.0)) return t0_db;
  const double target = std::log(p0) + std::log1p(-std::clamp(u, 0.0, 1.0 - 1e-16));
  double lo = t0_db, hi = t0_db + 1.0;
  while (std::log(std::max(exceedance(hi), 1e-300)) > target && hi < t0_db + 200.0) hi = t0_db + 2.0 * (hi - t0_db);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (std::log(std::max(exceedance(mid), 1e-300)) > target) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

NoiseTailSampler::NoiseTailSampler(const NoiseDetectionValue& value, double t0_db) : t0_db_(t0_db) {
  p0_ = value.exceedance(t0_db);
  if (!(p0_ > 0.0)) return;
  const double log_p0 = std::log(p0_);
  // ln P(D > t) on a fine grid until it is 1e-12 of P(D > t0): the conditional tail, inverted by interpolation.
  for (int j = 0; j < 100000; ++j) {
    const double p = value.exceedance(t0_db + j * kStepDb);
    log_p_.push_back(std::log(std::max(p, 1e-300)) - log_p0);
    if (log_p_.back() < -27.6) break;
  }
}

double NoiseTailSampler::draw(double u) const {
  if (log_p_.size() < 2) return t0_db_;
  const double target = std::log1p(-std::clamp(u, 0.0, 1.0 - 1e-16));  // ln of the conditional tail
  // log_p_ falls from 0: the first entry under the target.
  const auto it = std::upper_bound(log_p_.begin(), log_p_.end(), target, [](double a, double b) { return a > b; });
  if (it == log_p_.end()) return t0_db_ + (log_p_.size() - 1) * kStepDb;
  const std::size_t j = static_cast<std::size_t>(it - log_p_.begin());
  if (j == 0) return t0_db_;
  const double a = log_p_[j - 1], b = log_p_[j];
  return t0_db_ + (static_cast<double>(j - 1) + (a - target) / (a - b)) * kStepDb;
}

}  // namespace mrio::sim
