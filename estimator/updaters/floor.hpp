#pragma once
/// Floor: the radar's returns from the floor as a height measurement. A ground platform or a hand carries the
/// radar at a height the floor fixes, and the floor is in view: every return whose world height lies within a
/// band of the floor's is read as the floor, and the weighted mean of their heights is measured against the
/// floor's height, a state block (`StateBlock::kFloorHeight`). That bounds the height, which nothing else does
/// without a barometer: the registration's height climbs with the array's elevation bias (the map height
/// takes that up) and the velocity's vertical drifts with it.
///
/// The floor's height starts unknown. The updater gathers the heights of the returns below the radar (relative
/// to the body, so that they stay valid while the body moves) until it has `init_points`, takes their densest
/// band (a mean shift from the band holding most of them: the floor is a thin layer, walls and objects spread
/// over heights), and sets the block there, correlated with the body's height as a new landmark is (its
/// variance the body height's plus `scene_sigma_m`^2). The returns in the band are not all the floor's: wall
/// feet and low objects lift their mean by centimetres that change along the path, `scene_sigma_m` per scan.

#include <vector>

#include "estimator/updaters/updater.hpp"

namespace mrio {

struct FloorConfig {
  bool enabled = true;
  double band_m = 0.3;                ///< a return within this of the floor's height is read as the floor [m]
  double min_below_radar_m = 0.3;     ///< and it lies at least this far below the radar [m]
  double max_range_m = 10.0;          ///< and nearer than this [m]
  int min_points = 3;                 ///< fewer floor returns in a scan: no measurement ("too few floor points")
  double elevation_sigma_rad = 0.05;  ///< a return's height error per metre of range (the array's elevation) [rad]
  double point_sigma_m = 0.05;        ///< and at zero range (the floor's roughness, the range error) [m]
  double scene_sigma_m = 0.05;        ///< how far the band's mean sits off the floor, varying along the path [m]
  double gate_chi2 = 10.83;           ///< chi^2, 1 dof, 99.9%
  int init_points = 40;               ///< returns below the radar gathered before the floor is located
  /// The floor's band must hold this many times the returns of the two band widths above it (0: take the
  /// densest band whatever it is)
  double min_peak_ratio = 0.0;
};

/// The floor's height in a set of heights: the centre of the densest band of half-width `band` (a mean shift
/// started at the band holding most of them). NaN for an empty set.
double densest_band(std::vector<double> heights, double band);

class FloorUpdater : public Updater {
 public:
  explicit FloorUpdater(const FloorConfig& config) : config_(config) {}
  std::string_view name() const override { return "floor"; }
  /// Uses ctx.scan; locates the floor first (not attempted while it gathers returns).
  UpdaterResult update(Ukf& ukf, const ScanContext& ctx) override;
  /// Whether the filter's floor block has been set (false again after a rewind to before that).
  static bool located(const Ukf& ukf) { return floor_located(ukf); }

 private:
  FloorConfig config_;
  std::vector<double> below_;   ///< heights of usable returns relative to the body's, while the floor is not located
  std::vector<double> around_;  ///< and of every return below the radar's height plus a band
};

}  // namespace mrio
