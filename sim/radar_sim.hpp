#pragma once
/// Geometric-mode FMCW radar simulation of a TI AWR1843 (or IWR6843AOP) running the SDK 3.x out-of-box chain.
///
/// Rays over the antenna's field of view hit the scene; each hit returns power by the radar equation with
/// the two-way antenna gain and the material's diffuse and specular backscatter, and a phase. Hits are
/// summed coherently into range-Doppler cells of the .cfg's resolution, per virtual antenna of the board's
/// array (`RadarSimConfig::array`, sim/antenna_array.hpp: the BOOST's 8 azimuth + 4 elevated, or the AOP's
/// 4 x 4 grid with four holes), with receiver noise. Detection runs CFAR along range (CASO) and Doppler
/// (CA) with the .cfg's thresholds and peak grouping; angles come from a 64-point azimuth FFT and the
/// elevation phase (BOOST) or a 64-point azimuth FFT per row and a 64-point elevation FFT across the rows
/// at the azimuth peak (AOP). Multipath (mirror images via specular surfaces), angle sidelobes,
/// CFAR false alarms and Swerling fluctuation are switchable. Every point carries its truth.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <complex>
#include <cstdint>
#include <vector>

#include "estimator/radar_config.hpp"
#include "estimator/types.hpp"
#include "sim/antenna_array.hpp"
#include "sim/cfar_noise.hpp"
#include "sim/raycaster.hpp"
#include "sim/scene.hpp"
#include "sim/walkers.hpp"

namespace mrio::sim {

/// Phenomena that make real clouds hard, each switchable.
struct RadarPhenomena {
  bool multipath = true;     ///< specular second-order bounces: mirror images behind walls, below the floor
  bool sidelobes = true;     ///< angle-sidelobe peaks of strong reflectors (else a Hann taper and no sidelobe peaks)
  bool false_alarms = true;  ///< CFAR false alarms / interference points
  bool fluctuation = true;   ///< random scatterer phase per frame (Swerling II): weak points come and go
  /// TX-RX leakage and mount/radome returns: scatterers fixed in the radar frame under 0.5 m, so zero
  /// Doppler whatever the motion, as the chip shows them; the .cfg's cfarFovCfg range limit removes them
  /// as it does on the chip. Off by default (the shipped scenarios and results predate it).
  bool near_field = false;
  /// The 3-leg paths of each bounce, radar -> mirror -> target -> radar and the reverse, where the target sees
  /// the radar: ghosts at half the total path whose Doppler, -v . (u1 + u3) / 2, fits neither arrival
  /// direction (the symmetric mirror image's does). Off by default (the shipped results predate it).
  bool asymmetric_multipath = false;
};

/// How the speckle of a surface (the phase of the scatterers within one ray's patch) changes over time.
enum class Speckle {
  kPerFrame,   ///< redrawn every frame (Swerling II): a still radar in a still scene sees its cloud flicker
  /// Fixed to the patch of surface a ray hits (a speckle_cell_m grid cell of that object) and, for a bounce,
  /// to both patches: frozen while nothing moves, redrawn as the rays sweep across the surfaces. The bounce's
  /// scatter off a rough mirror is drawn from its patch too. A point scatterer keeps one phase.
  kGeometric,
};

/// Where false alarms come from.
enum class FalseAlarmModel {
  kUniform,  ///< false_alarms_per_frame points, anywhere, at uniform random Doppler, just above the threshold
  /// Receiver noise crossing the .cfg's CFAR: every cell without a return holds noise; the number of those
  /// whose detection value reaches the thresholds follows from the detector's noise statistics (the antenna
  /// mean of 12 log-exponential powers), and each is run through the chip's CFAR, peak grouping and angle
  /// estimation like any cell. At the shipped 15 dB thresholds this is about never, as on the chip.
  kCfar,
};

/// Simulator parameters beyond the .cfg.
struct RadarSimConfig {
  ArrayBoard array = ArrayBoard::kAwr1843Boost;  ///< the board's antennas (the .cfg cannot say which)
  /// Ray spacing in azimuth [deg]. Each ray carries its solid angle, so the clouds' statistics do not depend on
  /// it down to about 1 x 2 deg (docs/simulator.md): 1.0 x 2.0 is the coarsest grid whose points, ghosts and SNR
  /// stay with the finer grids' (0.7 x 1.4 until session 19, at half the speed).
  double ray_step_az_deg = 1.0;
  double ray_step_el_deg = 2.0;          ///< ray spacing in elevation [deg]
  double fov_az_deg = 120.0;             ///< full azimuth span of the rays (cut further by aoaFovCfg) [deg]
  double fov_el_deg = 40.0;              ///< full elevation span of the rays [deg]
  double beamwidth_az_deg = 100.0;       ///< one-way -3 dB full beamwidth in azimuth [deg]
  double beamwidth_el_deg = 40.0;        ///< one-way -3 dB full beamwidth in elevation [deg]
  double snr_reference_db = 30.0;        ///< SNR of a 1 m^2 target at 10 m on boresight, after processing gain [dB]
  int max_points = 64;                   ///< at most this many points per frame, strongest first (UART budget)
  double false_alarms_per_frame = 1.0;   ///< mean number of false-alarm points per frame
  double multipath_min_specular = 0.15;  ///< surfaces at least this specular act as mirrors
  double platform_radius_m = 0.3;        ///< bounces passing this close to the radar are shadowed by its platform [m]
  double array_phase_error_deg = 6.0;  ///< rms phase mismatch per virtual antenna, before the .cfg's compensation [deg]
  std::uint64_t device_seed = 0;       ///< draws that mismatch: one physical radar (0: the run's seed)
  double noise_floor_db = 55.0;        ///< reported noise level [dB]
  double stamp_jitter_s = 0.0005;      ///< std of the host timestamp error of a frame [s]
  double time_offset_s = 0.0;          ///< constant radar stamp - true time (a radar-IMU clock offset) [s]
  int near_field_returns = 6;                  ///< fixed near-field scatterers (the device's, from its seed)
  double near_field_min_m = 0.06, near_field_max_m = 0.5;  ///< their ranges [m]
  double near_field_snr_db = 25.0;             ///< their mean SNR, each within +-6 dB of it [dB]
  Speckle speckle = Speckle::kPerFrame;  ///< how fluctuation evolves (when phenomena.fluctuation is on)
  double speckle_cell_m = 0.02;          ///< patch size of geometric speckle [m] (~ a ray's footprint at 2 m)
  FalseAlarmModel false_alarm_model = FalseAlarmModel::kUniform;  ///< when phenomena.false_alarms is on
  RadarPhenomena phenomena;
};

/// The seed that draws the radar's own phase mismatch: its device_seed, or the run's seed when that is 0.
inline std::uint64_t device_seed_of(const RadarSimConfig& config, std::uint64_t run_seed) {
  return config.device_seed ? config.device_seed : run_seed;
}

/// One simulated frame with the truth needed to check it.
struct RadarFrame {
  RadarScan scan;
  std::vector<Eigen::Vector3d> p_true_radar;  ///< per detection: where its dominant scatterer (or mirror image) is
  std::vector<double> range_true_m;           ///< per detection: true range of that scatterer [m]
  int rays = 0;                               ///< primary rays cast
  int secondary_rays = 0;                     ///< multipath rays cast
};

/// The zero-Doppler column of the radar cube: per range bin with energy, its 12 virtual antennas (after the
/// .cfg's phase compensation, noise included). What the chip's range-bias and phase measurement reads.
struct ZeroDopplerProfile {
  std::vector<int> range_bin;
  std::vector<std::array<std::complex<float>, 12>> antennas;
};

/// Where a frame's time goes (thread CPU time, summed over the frames simulate() was given this record):
/// what bench_sim reports. Costs nothing when not asked for, under 1% when asked.
struct RadarSimTimings {
  double primary_cast_s = 0.0;  ///< the primary fan through Embree
  double primary_s = 0.0;       ///< primary returns: shading, accumulation, bounce set-up (walkers included)
  double bounce_cast_s = 0.0;   ///< the bounces through Embree
  double bounce_s = 0.0;        ///< their returns, and the 3-leg paths' set-up
  double three_leg_s = 0.0;     ///< the 3-leg paths' occlusion rays and returns
  double scatterers_s = 0.0;    ///< point scatterers (one occlusion ray each) and the near field
  double accumulate_s = 0.0;    ///< every return's phasors summed into its cells' antennas
  double noise_s = 0.0;         ///< receiver noise and detection values of every cell with energy
  double detection_s = 0.0;     ///< CFAR, peak grouping, angles, the point budget
  long returns = 0;             ///< returns accumulated (a return split over two range bins counts once)
  long cells = 0;               ///< range-Doppler cells with energy
  int frames = 0;
  double total_s() const {
    return primary_cast_s + primary_s + bounce_cast_s + bounce_s + three_leg_s + scatterers_s + accumulate_s + noise_s +
           detection_s;
  }
};

/// The simulator, built once per scene and configuration; simulate() is const and thread-safe.
class RadarSimulator {
 public:
  RadarSimulator(const Scene& scene, const RayCaster& caster, const RadarConfig& cfg, const RadarSimConfig& config,
                 std::uint64_t seed);

  /// Simulates one frame at radar pose T_world_radar moving with v_radar (radar-frame linear velocity of the
  /// radar's origin, rotation included). `stream` seeds this frame's noise (use the frame index). With
  /// `zero_doppler`, also returns the cube's zero-Doppler column. `walkers`: the people in the scene at this
  /// instant (they occlude the scene and return with their own Doppler, labelled SourceKind::kActor).
  /// `timings`: adds this frame's stage times to it.
  RadarFrame simulate(TimeNs t, std::uint64_t frame, const Eigen::Isometry3d& T_world_radar,
                      const Eigen::Vector3d& v_radar, std::uint64_t stream, ZeroDopplerProfile* zero_doppler = nullptr,
                      const std::vector<WalkerPose>* walkers = nullptr, RadarSimTimings* timings = nullptr) const;

  /// The frame's code path: AVX2 where the CPU has it (the default), else the baseline x86-64. Both give the
  /// same bytes; forcing the baseline is for tests and benchmarks that compare the two. Not while simulating.
  void force_baseline_isa(bool force);
  bool uses_avx2() const;

  /// The device's own phase mismatch per virtual antenna (unit phasors, radar-cube order; the AOP's inverted
  /// RX included), before compensation: the truth a phase calibration is scored against.
  const std::array<std::complex<float>, 12>& antenna_mismatch() const { return mismatch_; }

  int rays_per_frame() const { return static_cast<int>(directions_.size()); }
  /// Receiver-noise cells a frame that reach 3 dB under the larger CFAR threshold (FalseAlarmModel::kCfar;
  /// 0 otherwise): each is judged by the chip's CFAR, and a few of them pass.
  double noise_candidates_per_frame() const { return fa_rate_; }
  const RadarDerived& derived() const { return derived_; }

 private:
  // simulate()'s body (radar_frame.inc), compiled for each instruction set.
  RadarFrame simulate_baseline(TimeNs t, std::uint64_t frame, const Eigen::Isometry3d& T_world_radar,
                               const Eigen::Vector3d& v_radar, std::uint64_t stream, ZeroDopplerProfile* zero_doppler,
                               const std::vector<WalkerPose>* walkers, RadarSimTimings* timings) const;
  RadarFrame simulate_avx2(TimeNs t, std::uint64_t frame, const Eigen::Isometry3d& T_world_radar,
                           const Eigen::Vector3d& v_radar, std::uint64_t stream, ZeroDopplerProfile* zero_doppler,
                           const std::vector<WalkerPose>* walkers, RadarSimTimings* timings) const;
  bool avx2_ = false;
  const Scene& scene_;
  const RayCaster& caster_;
  RadarConfig cfg_;
  RadarDerived derived_;
  RadarSimConfig config_;
  std::uint64_t seed_;
  std::vector<Eigen::Vector3f> directions_;       // unit rays in the radar frame
  std::vector<float> ray_gain_;                   // two-way antenna gain x solid angle of each ray (linear)
  std::vector<double> ray_two_way_;               // the two-way antenna gain alone
  struct Steering {
    std::complex<float> step_x, el_phase;  // phase step per azimuth antenna, and to the elevated row
  };
  static Steering steering(const Eigen::Vector3f& u_radar);
  std::vector<Steering> ray_steering_;            // each ray's (a return along it: no sine or cosine per return)
  std::array<std::complex<float>, 12> mismatch_;  // the device's per-antenna phase mismatch
  struct NearFieldReturn {
    Eigen::Vector3f u;  // direction, radar frame
    double range_m, snr;
  };
  std::vector<NearFieldReturn> near_field_;  // the device's, from its seed
  struct Cfar {
    double thr_r, thr_d;  // thresholds [dB]
    int wr, gr, wd, gd;   // windows and guards [cells]
    int mode_r;           // 0 CA, 1 CAGO, 2 CASO
    // Peak grouping per pass, as the .cfg's peakGroupingEn of each cfarCfg line: the chip's CFAR engine keeps a
    // detection only where it is a peak among its neighbours along that pass's own axis.
    bool group_r, group_d;
  } cfar_;
  // Receiver-noise false alarms (FalseAlarmModel::kCfar): candidates are noise cells above fa_tail_'s
  // threshold, at fa_rate_ a frame, drawn uniformly over the range bins fa_rb_[0..1] and signed Doppler bins
  // fa_db_[0..1].
  double fa_rate_ = 0.0;
  NoiseTailSampler fa_tail_;
  int fa_rb_[2] = {0, -1}, fa_db_[2] = {0, -1};
  std::complex<float> calibration_[12];           // mismatch times the .cfg's compensation coefficient
  std::complex<float> twiddle_[64][8];            // azimuth DFT twiddles
  bool grid_ = false;                             // the AOP: angles from the 2-D grid of array_
  VirtualArray array_;                            // its antennas (grid_ only)
  double max_backscatter_ = 0.0;                  // brightest backscatter of any scene material (bounds multipath)
  std::vector<std::uint64_t> patch_seed_;  // each object's geometric-speckle seed (its patches' keys start there)
  // A material's constants as the frame's shading takes them, each computed as the shading did per return.
  struct Shading {
    float lobe = 0.0f;          // 1 / (2 r^2) of the specular lobe, r its width [rad], at least 0.5 deg
    float diffuse = 0.0f;       // (1 - specular) reflectivity (float: the monostatic backscatter)
    float specular = 0.0f;      // specular (float)
    double diffuse_d = 0.0;     // (1 - specular) reflectivity (double: the bistatic scatter)
    double specular_d = 0.0;    // specular
    double height_term = 0.0;   // 4 pi h [m] of the Rayleigh roughness loss
    float bounce_rough = 0.0f;  // the bounce's lobe width [rad] (roughness_deg, no floor)
  };
  static Shading shading(const Material& m);
  std::vector<Shading> object_shading_;  // each object's material's
};

}  // namespace mrio::sim
