#include "sim/phase_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"
#include "sim/raycaster.hpp"
#include "sim/rng.hpp"
#include "sim/scene.hpp"

namespace mrio::sim {

namespace {

constexpr int kAnt = kCompVirtualAntennas;
constexpr double kPi = 3.14159265358979323846;

/// RMS phase of unit phasors about their circular mean (the common phase is no error) [deg].
double rms_phase_deg(const std::array<std::complex<double>, kAnt>& z) {
  std::complex<double> mean = 0.0;
  for (const auto& c : z) mean += c / std::abs(c);
  const std::complex<double> ref = std::conj(mean / std::abs(mean));
  double ss = 0.0;
  for (const auto& c : z) ss += std::pow(std::arg(c * ref), 2);
  return std::sqrt(ss / kAnt) * 180.0 / kPi;
}

}  // namespace

Scene reflector_room(const Eigen::Vector3f& reflector, float rcs_m2) {
  Scene s;
  s.name = "phase calibration room";
  s.file = "(built in)";
  Material foam;
  foam.name = "absorber";
  foam.reflectivity = 1e-3;
  foam.specular = 0.0;
  s.materials.push_back(foam);
  s.objects.push_back({"backdrop", "wall", 0});
  s.objects.push_back({"corner reflector", "mesh", 0});
  const float x = reflector.x() + 3.0f, h = 6.0f;
  const Eigen::Vector3f a(x, -h, -h), b(x, h, -h), c(x, h, h), d(x, -h, h);
  s.add_triangle(a, b, c, 0);
  s.add_triangle(a, c, d, 0);
  PointScatterer p;
  p.p_world = reflector;
  p.normal = -Eigen::Vector3f::UnitX();
  p.rcs_m2 = rcs_m2;
  p.object = 1;
  s.scatterers.push_back(p);
  s.bounds_min = Eigen::Vector3d(0, -h, -h);
  s.bounds_max = Eigen::Vector3d(x, h, h);
  return s;
}

PhaseCalibrationResult measure_range_bias_and_phase(const RadarConfig& cfg, const RadarSimConfig& radar,
                                                    std::uint64_t run_seed, const PhaseCalibrationSetup& setup) {
  if (setup.target_distance_m <= 0.0 || setup.search_window_m <= 0.0)
    throw Error("phase calibration: target distance and search window must be positive");
  if (setup.frames < 1) throw Error("phase calibration: need at least one frame");
  PhaseCalibrationResult out;
  Rng rng(derive_seed(setup.seed, 77));
  // Drawn z, y, x: one order for every compiler (argument order is unspecified; this is GCC's, right to left, which the shipped results were made with).
  const double dz = rng.normal(setup.placement_sigma_m), dy = rng.normal(setup.placement_sigma_m),
               dx = rng.normal(setup.placement_sigma_m);
  out.reflector_radar = Eigen::Vector3d(setup.target_distance_m + dx, dy, dz);
  const Scene room = reflector_room(out.reflector_radar.cast<float>(),
                                    static_cast<float>(std::pow(10.0, setup.reflector_rcs_dbsm / 10.0)));
  const RayCaster caster(room);
  RadarConfig unity = cfg;
  unity.range_phase_comp = RangePhaseCompCfg{};
  RadarSimConfig sim = radar;
  sim.device_seed = device_seed_of(radar, run_seed);  // the device the runs of that seed simulate
  // The simulator's noise streams follow the run seed; the device is pinned by device_seed above.
  const RadarSimulator simulator(room, caster, unity, sim, derive_seed(setup.seed, 78));
  const RadarDerived& d = simulator.derived();
  const double res = d.range_resolution_m;
  const int lo = static_cast<int>(std::ceil((setup.target_distance_m - setup.search_window_m) / res));
  const int hi = static_cast<int>(std::floor((setup.target_distance_m + setup.search_window_m) / res));

  // Per frame: the strongest zero-Doppler bin in the window and its neighbours; every antenna referred to
  // antenna 0's phase, so the reflector's random phase per frame (Swerling) drops out before averaging.
  std::array<std::complex<double>, kAnt> sum{};
  double power_num = 0.0, power_den = 0.0, peak_power = 0.0;
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  ZeroDopplerProfile profile;
  for (int f = 0; f < setup.frames; ++f) {
    simulator.simulate(0, static_cast<std::uint64_t>(f), pose, Eigen::Vector3d::Zero(), static_cast<std::uint64_t>(f),
                       &profile);
    auto power_at = [&](int rb) {
      for (std::size_t i = 0; i < profile.range_bin.size(); ++i) {
        if (profile.range_bin[i] != rb) continue;
        double p = 0.0;
        for (const auto& x : profile.antennas[i]) p += std::norm(x);
        return std::make_pair(static_cast<int>(i), p);
      }
      return std::make_pair(-1, 0.0);
    };
    int best = -1, best_rb = 0;
    double best_p = 0.0;
    for (int rb = lo; rb <= hi; ++rb) {
      const auto [i, p] = power_at(rb);
      if (i >= 0 && p > best_p) best = i, best_rb = rb, best_p = p;
    }
    if (best < 0) continue;
    const auto& x = profile.antennas[static_cast<std::size_t>(best)];
    const std::complex<double> ref = std::conj(std::complex<double>(x[0])) / std::abs(std::complex<double>(x[0]));
    for (std::size_t n = 0; n < sum.size(); ++n) sum[n] += std::complex<double>(x[n]) * ref;
    // Range: the power centroid of the peak and its two neighbours (the tone is shared between bins).
    for (int k = -1; k <= 1; ++k) {
      const double p = power_at(best_rb + k).second;
      power_num += p * (best_rb + k) * res;
      power_den += p;
    }
    peak_power += best_p / kAnt;
  }
  if (power_den <= 0.0 || peak_power / setup.frames < 100.0)  // 20 dB per antenna at least
    throw Error("phase calibration: no reflector peak within " + format_double(setup.search_window_m) + " m of " +
                format_double(setup.target_distance_m) + " m (the configuration reaches " +
                format_double(std::round(d.max_range_usable_m * 100.0) / 100.0) + " m)");
  out.peak_range_m = power_num / power_den;
  out.peak_snr_db = 10.0 * std::log10(peak_power / setup.frames);
  out.comp.range_bias_m = out.peak_range_m - setup.target_distance_m;
  double min_mag = 1e300;
  for (const auto& c : sum) min_mag = std::min(min_mag, std::abs(c));
  std::array<std::complex<double>, kAnt> mismatch, residual;
  // Rounded as the .cfg line prints them, so the reported residual is that of the line the user pastes.
  auto round5 = [](double v) { return std::round(v * 1e5) / 1e5; };
  out.comp.range_bias_m = round5(out.comp.range_bias_m);
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const std::complex<double> c = min_mag * std::conj(sum[i]) / std::norm(sum[i]);
    out.comp.coefficients[i] = {round5(c.real()), round5(c.imag())};
    mismatch[i] = std::complex<double>(simulator.antenna_mismatch()[i]);
    residual[i] = mismatch[i] * out.comp.coefficients[i];
  }
  out.mismatch_rms_deg = rms_phase_deg(mismatch);
  out.residual_rms_deg = rms_phase_deg(residual);
  return out;
}

}  // namespace mrio::sim
