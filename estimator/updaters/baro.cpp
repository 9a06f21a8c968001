#include "estimator/updaters/baro.hpp"

#include <algorithm>
#include <cmath>

namespace mrio {

namespace {
// ICAO standard atmosphere at sea level.
constexpr double kGasConstant = 8.3144598;  // R [J/(mol K)]
constexpr double kMolarMassAir = 0.0289644;  // M [kg/mol]
constexpr double kStandardGravity = 9.80665;  // g0 [m/s^2]
constexpr double kStandardTemperature = 288.15;  // T0 [K]
constexpr double kScaleHeight = kGasConstant * kStandardTemperature / (kStandardGravity * kMolarMassAir);  // [m]
}  // namespace

double barometric_height_m(double pressure_pa, double reference_pa) {
  return kScaleHeight * std::log(reference_pa / pressure_pa);
}

double pressure_at_height_pa(double height_m, double reference_pa) {
  return reference_pa * std::exp(-height_m / kScaleHeight);
}

bool BaroBuffer::insert(const BaroSample& s) {
  if (!s.valid() || (!samples_.empty() && s.t <= samples_.back().t)) return false;
  samples_.push_back(s);
  if (!reference_pa_) {
    reference_sum_ += s.pressure_pa;
    reference_t_sum_ += static_cast<double>(s.t - samples_.front().t);
    if (++reference_n_ >= reference_samples_) {
      reference_pa_ = reference_sum_ / reference_n_;
      reference_t_ = samples_.front().t + static_cast<TimeNs>(std::llround(reference_t_sum_ / reference_n_));
    }
  }
  return true;
}

std::optional<BaroMean> BaroBuffer::mean(TimeNs t0, TimeNs t1, double reference_height_m) const {
  if (!reference_pa_) return std::nullopt;
  BaroMean m;
  double h = 0.0, dt = 0.0;
  const auto first =
      std::upper_bound(samples_.begin(), samples_.end(), t0, [](TimeNs t, const BaroSample& s) { return t < s.t; });
  for (auto it = first; it != samples_.end() && it->t <= t1; ++it) {
    const BaroSample& s = *it;
    h += barometric_height_m(s.pressure_pa, *reference_pa_);
    dt += static_cast<double>(s.t - t1);
    ++m.n;
  }
  if (m.n == 0) return std::nullopt;
  m.height_m = h / m.n + reference_height_m;
  m.t = t1 + static_cast<TimeNs>(std::llround(dt / m.n));
  return m;
}

void BaroBuffer::trim_before(TimeNs t) {
  // Never the reference's first sample before the reference is formed (its time sum counts from it).
  while (reference_pa_ && !samples_.empty() && samples_.front().t < t) samples_.pop_front();
}

UpdaterResult BaroUpdater::update(Ukf& ukf, const ScanContext& ctx) {
  if (!ctx.baro || !ukf.layout().has(StateBlock::kBaroBias)) return not_attempted(name());
  // The samples' mean time lies inside the interval, before the state's time t1: the height there is the
  // state's carried back along its vertical velocity.
  const double tau = ns_to_seconds(ctx.baro->t - ctx.t1);
  const auto h = [&](const NavState& x) -> Eigen::VectorXd {
    Eigen::VectorXd z(1);
    z[0] = x.p_world.z() + x.v_world.z() * tau + x.baro_bias_m;
    return z;
  };
  Eigen::VectorXd z(1);
  z[0] = ctx.baro->height_m;
  Eigen::MatrixXd R(1, 1);
  R(0, 0) = config_.sigma_m * config_.sigma_m / ctx.baro->n;
  return result_of(name(), ukf.update_vector(h, z, R, config_.gate_chi2));
}

}  // namespace mrio
