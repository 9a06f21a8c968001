#include "estimator/health.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace mrio {

namespace {

// Regularised lower incomplete gamma P(a, x): its series below a + 1, the continued fraction of
// Q = 1 - P above (Lentz's method), as in any numerical analysis text.
double gamma_p(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_front = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return sum * std::exp(log_front);
  }
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return 1.0 - std::exp(log_front) * h;
}

}  // namespace

double chi2_cdf(double x, double dof) {
  return gamma_p(0.5 * dof, 0.5 * x);
}

namespace {

double chi2_quantile_uncached(double p, double dof) {
  // Bisection on the CDF (monotone); the bracket grows until it holds p.
  double lo = 0.0, hi = std::max(1.0, dof);
  while (chi2_cdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi2_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double chi2_quantile(double p, double dof) {
  // A run asks for the same few (p, dof) at every scan (each updater's gate and its 95% interval): each is
  // computed once per thread, a bisection of some fifty incomplete gamma functions.
  struct Entry {
    double p, dof, value;
  };
  thread_local std::vector<Entry> known;
  for (const Entry& e : known)
    if (e.p == p && e.dof == dof) return e.value;
  const double value = chi2_quantile_uncached(p, dof);
  if (known.size() < 64) known.push_back({p, dof, value});
  return value;
}

double UpdaterHealth::nis_mean_low_99() const {
  return nis_count ? chi2_quantile(0.005, dof_sum) / nis_count : 0.0;
}

double UpdaterHealth::nis_mean_high_99() const {
  return nis_count ? chi2_quantile(0.995, dof_sum) / nis_count : 0.0;
}

bool UpdaterHealth::nis_inconsistent() const {
  if (nis_count == 0) return false;
  const double m = nis_mean();
  return m < nis_mean_low_99() || m > nis_mean_high_99();
}

UpdaterHealth& HealthMonitor::entry(std::string_view name) {
  for (auto& u : updaters_)
    if (u.name == name) return u;
  UpdaterHealth u;
  u.name = std::string(name);
  updaters_.push_back(std::move(u));
  return updaters_.back();
}

void HealthMonitor::add(const UpdaterResult& r) {
  UpdaterHealth& u = entry(r.name);
  if (!r.attempted) return;
  ++u.attempted;
  if (!r.fallback.empty()) ++u.fallbacks[std::string(r.fallback)];
  if (r.accepted) {
    ++u.accepted;
    u.refused_in_a_row = 0;
  } else {
    ++u.refused[std::string(r.reason)];
  }
  if (std::isfinite(r.nis) && r.dof > 0) {
    ++u.nis_count;
    u.nis_sum += r.nis;
    u.dof_sum += r.dof;
    if (r.nis >= chi2_quantile(0.025, r.dof) && r.nis <= chi2_quantile(0.975, r.dof)) ++u.nis_inside_95;
  }
  if (!r.accepted && r.reason == "gated") {
    u.max_refused_in_a_row = std::max(u.max_refused_in_a_row, ++u.refused_in_a_row);
    if (u.refused_in_a_row == config_.max_refused_in_a_row && pending_blow_up_.empty())
      pending_blow_up_ = u.name + " refused by its gate " + std::to_string(u.refused_in_a_row) + " times in a row";
  }
}

void HealthMonitor::diverge(TimeNs t, const std::string& what) {
  if (diverged_) return;
  diverged_ = true;
  diverged_at_ = t;
  divergence_ = what;
}

void HealthMonitor::check(const Ukf& ukf, TimeNs t) {
  if (!pending_blow_up_.empty()) {
    diverge(t, "innovation blow-up: " + pending_blow_up_);
    pending_blow_up_.clear();
  }
  const NavState& x = ukf.state();
  if (!x.p_world.allFinite() || !x.v_world.allFinite() || !x.q_world_body.coeffs().allFinite() ||
      !ukf.covariance().allFinite()) {
    diverge(t, "non-finite state or covariance");
    return;
  }
  const int ip = ukf.layout().offset(StateBlock::kPosition);
  const double sigma = std::sqrt(ukf.covariance().diagonal().segment<3>(ip).maxCoeff());
  if (sigma > config_.max_position_sigma_m) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "covariance blow-up: position sigma %.1f m (limit %.1f m)", sigma,
                  config_.max_position_sigma_m);
    diverge(t, buf);
  }
}

void HealthMonitor::fall_back(TimeNs t, const std::string& why) {
  if (fallback_) return;
  fallback_ = true;
  fallback_at_ = t;
  fallback_why_ = why;
}

HealthReport HealthMonitor::report() const {
  HealthReport r;
  r.updaters = updaters_;
  r.diverged = diverged_;
  r.diverged_at = diverged_at_;
  r.divergence = divergence_;
  r.motion_fallback = fallback_;
  r.motion_fallback_at = fallback_at_;
  r.motion_fallback_reason = fallback_why_;
  char buf[512];
  if (fallback_) {
    std::snprintf(buf, sizeof buf, "motion model: strapdown with the Doppler velocity from t = %.3f s on: %s",
                  ns_to_seconds(fallback_at_), fallback_why_.c_str());
    r.warnings.emplace_back(buf);
  }
  for (const auto& u : updaters_) {
    if (!u.nis_inconsistent()) continue;
    r.nis_flag = true;
    std::snprintf(buf, sizeof buf, "%s: NIS mean %.3g over %d innovations (%.3g dof each) outside its 99%% interval "
                  "[%.3g, %.3g]: its noise model does not fit the data",
                  u.name.c_str(), u.nis_mean(), u.nis_count, u.dof_mean(), u.nis_mean_low_99(), u.nis_mean_high_99());
    r.warnings.emplace_back(buf);
  }
  if (diverged_) {
    std::snprintf(buf, sizeof buf, "diverged at t = %.3f s: %s", ns_to_seconds(diverged_at_), divergence_.c_str());
    r.warnings.emplace_back(buf);
  }
  return r;
}

}  // namespace mrio
