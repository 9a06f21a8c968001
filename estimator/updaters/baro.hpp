#pragma once
/// Barometer: the height the air pressure gives, against the filter's height plus the barometer's bias (a
/// state block: weather and ventilation move the pressure of a room by metres over an hour, so a barometer
/// measures height changes, not height). ekf_rio's altimeter update, inside our filter. The samples of the
/// filter's interval are averaged into one measurement at their mean time; their noise is white at the rates
/// barometers run (the real bag's 51 Hz samples: 0.92 m each, 0.40 m over 5, 0.15 m over 50).

#include <deque>
#include <optional>

#include "estimator/updaters/updater.hpp"

namespace mrio {

/// Height above the reference pressure's level by the standard atmosphere's hypsometric formula,
/// h = (R T0 / (g0 M)) ln(p_ref / p) [m]; the constants are the ICAO standard atmosphere's (15 C).
double barometric_height_m(double pressure_pa, double reference_pa);
/// The inverse: the pressure at `height_m` above the level where it is `reference_pa` [Pa].
double pressure_at_height_pa(double height_m, double reference_pa);

struct BaroConfig {
  bool enabled = true;        ///< used when the data has a barometer (a dataset's baro.csv, a live sensor)
  double sigma_m = 1.0;       ///< white noise of one sample, as height [m]
  double gate_chi2 = 10.83;   ///< chi^2, 1 dof, 99.9%
  int reference_samples = 25; ///< samples averaged into the reference pressure (height 0 is the filter's there)
};

/// The pipeline's barometer samples: the reference pressure, and the samples of each filter interval.
class BaroBuffer {
 public:
  explicit BaroBuffer(int reference_samples) : reference_samples_(reference_samples) {}
  /// A sample; false (and nothing kept) when its pressure is not valid() or its time does not increase.
  bool insert(const BaroSample& s);
  bool empty() const { return samples_.empty(); }
  /// The reference pressure, once `reference_samples` samples have come.
  std::optional<double> reference_pa() const { return reference_pa_; }
  /// The first reference_samples samples' mean time (valid with the reference) [ns].
  TimeNs reference_t() const { return reference_t_; }
  /// The mean height above the reference of the samples stamped in (t0, t1], plus `reference_height_m` (the
  /// filter's height where the reference was taken); nullopt before the reference or without samples.
  std::optional<BaroMean> mean(TimeNs t0, TimeNs t1, double reference_height_m) const;
  /// Forgets the samples before t (kept: what a rewind to t needs).
  void trim_before(TimeNs t);

 private:
  int reference_samples_;
  std::deque<BaroSample> samples_;
  double reference_sum_ = 0.0;
  double reference_t_sum_ = 0.0;
  int reference_n_ = 0;
  std::optional<double> reference_pa_;
  TimeNs reference_t_ = 0;
};

class BaroUpdater : public Updater {
 public:
  explicit BaroUpdater(const BaroConfig& config) : config_(config) {}
  std::string_view name() const override { return "baro"; }
  /// Uses ctx.baro; not attempted without one.
  UpdaterResult update(Ukf& ukf, const ScanContext& ctx) override;

 private:
  BaroConfig config_;
};

}  // namespace mrio
