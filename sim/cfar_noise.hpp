#pragma once
#include <vector>

/// Statistics of the chip's detection value in a cell that holds receiver noise only, for CFAR false alarms.
///
/// The detection matrix of the SDK's chain is, per range-Doppler cell, the mean over the virtual antennas of
/// the log magnitudes. With unit-power complex Gaussian noise on each antenna, |x|^2 is a unit exponential E
/// and the cell's value is D = (10 / n) sum_i log10 E_i [dB]. Its mean is -10 gamma / ln 10 = -2.507 dB and
/// its variance (10 / ln 10)^2 (pi^2 / 6) / n. The upper tail, which decides how often noise crosses a CFAR
/// threshold, is far lighter than a Gaussian's: the sum S = sum ln E_i has the cumulant generating function
/// K(theta) = n ln Gamma(1 + theta), so P(D > t) follows from the Lugannani-Rice saddle-point formula, exact
/// to a few per cent down to the 1e-15 tails that a 15 dB threshold reaches.

namespace mrio::sim {

/// The noise-only detection value of an `antennas`-antenna cell.
class NoiseDetectionValue {
 public:
  explicit NoiseDetectionValue(int antennas);

  int antennas() const { return n_; }
  /// E[D] [dB].
  static double mean_db();
  /// sd of D [dB].
  double sd_db() const;
  /// P(D > t_db).
  double exceedance(double t_db) const;
  /// The value D takes when it is known to exceed t0_db, as the inverse of the conditional tail at u in
  /// [0, 1): u = 0 gives t0_db, u -> 1 the far tail.
  double quantile_above(double t0_db, double u) const;

 private:
  int n_;
};

/// Draws of the noise-only detection value above a fixed t0_db, from a table of its tail made once (fast
/// enough for every candidate of every frame; quantile_above agrees within 0.01 dB).
class NoiseTailSampler {
 public:
  NoiseTailSampler() = default;
  NoiseTailSampler(const NoiseDetectionValue& value, double t0_db);
  /// P(D > t0_db).
  double probability() const { return p0_; }
  /// The value at u in [0, 1) of the conditional tail's inverse.
  double draw(double u) const;

 private:
  static constexpr double kStepDb = 0.01;
  double t0_db_ = 0.0, p0_ = 0.0;
  std::vector<double> log_p_;  // ln P(D > t0 + j step) - ln P(D > t0)
};

/// Digamma psi(x) and trigamma psi'(x) for x > 0 (recurrence to x >= 12, then the asymptotic series).
double digamma(double x);
double trigamma(double x);

}  // namespace mrio::sim
