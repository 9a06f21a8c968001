#include "sim/radar_sim.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>

#include "estimator/error.hpp"
#include "sim/cfar_noise.hpp"
#include "sim/fast_math.hpp"
#include "sim/rng.hpp"

namespace mrio::sim {

namespace {

constexpr int kAz = 8;  // azimuth virtual antennas (TX1, TX3 x 4 RX), x = 0..7 in lambda/2
constexpr int kEl = 4;  // elevated virtual antennas (TX2 x 4 RX), x = 2..5, z = 1
constexpr int kAnt = kAz + kEl;
constexpr int kAngleFft = 64;  // zero-padded azimuth FFT of the SDK demo
constexpr double kPi = 3.14159265358979323846;
using cf = std::complex<float>;

struct Hit {
  float amp = 0.0f;  // sqrt of the per-antenna SNR
  float w_x = 0.0f;  // spatial frequency along the array axis (TI x, to the right)
  SourceKind kind = SourceKind::kDirect;
  int object = -1;
  Eigen::Vector3f p_radar = Eigen::Vector3f::Zero();  // scatterer (or mirror image) in the radar frame
};

struct Cell {
  int range_bin = 0, doppler_bin = 0;
  cf x[kAnt] = {};
  float signal_power = 0.0f;  // detection value: antenna mean of 10 log10 |x|^2 [dB]
  float power = 0.0f;         // antenna mean of |x|^2, noise included
  int first_hit = -1;         // head of this cell's list of contributions (HitLink); -1: noise only
  float tail_db = 0.0f;       // a false-alarm candidate: its noise is drawn with this detection value [dB]
  bool tail = false;
};

// A hit's membership in one cell (a hit split between two range bins belongs to two).
struct HitLink {
  int hit;
  int next;
};

// A return as add() leaves it: what the cells' antenna sums need, in the order the returns came. Its carrier and
// steering phasors are computed for a batch at a time (the same operations, so the same bytes as one by one).
struct PendingReturn {
  float amp = 0.0f, phase = 0.0f;     // sqrt SNR, carrier phase [rad]
  bool steered = false;               // the steering below is a primary ray's, precomputed
  float arg_x = 0.0f, arg_el = 0.0f;  // else the phase steps' arguments (pi * -u.y, pi * u.z) [rad]
  cf step_x, el_phase;
  float w[2] = {0.0f, 0.0f};  // amplitude shares of its two range bins
  int cell[2] = {-1, -1};     // their cells (-1: none)
};

struct Workspace {
  std::vector<Hit> hits;
  std::vector<Cell> cells;
  std::vector<HitLink> links;
  std::vector<int> cell_index;
  std::vector<Eigen::Vector3f> dirs_world;
  std::vector<RayHit> rays;
  std::vector<Eigen::Vector3f> bounce_origin, bounce_dir;
  std::vector<float> bounce_max, bounce_reflect;
  std::vector<int> bounce_ray;
  std::vector<std::uint64_t> bounce_place;
  std::vector<Eigen::Vector3f> bounce_centre;
  // Bounce candidates as the primary loop leaves them: the mirror direction before its roughness draw, whose
  // random bits are converted to normals for all of them at once after the loop (fast::normal_pairs).
  struct BounceCandidate {
    int ray;
    Eigen::Vector3f d2;  // mirror direction, unperturbed
    float rough;         // the lobe's width [rad]
    float reflect;
    std::uint64_t place;
    Eigen::Vector3f centre;
  };
  std::vector<BounceCandidate> bounce_cand;
  std::vector<std::uint64_t> bounce_bits[2];
  std::vector<float> bounce_normal[4];  // lx, ly, lz and the unused fourth
  std::vector<int> bounce_group;  // mirror and octant: bounces alike share a packet
  // The bounce arrays (and the 3-leg paths' below) at n slots: a frame sizes them for its candidates, writes
  // them in place and cuts them to what it kept (a vector of Eigen vectors' push_back is a call, to baseline code).
  void resize_bounces(std::size_t n) {
    bounce_origin.resize(n);
    bounce_dir.resize(n);
    bounce_max.resize(n);
    bounce_reflect.resize(n);
    bounce_ray.resize(n);
    bounce_place.resize(n);
    bounce_centre.resize(n);
    bounce_group.resize(n);
  }
  // 3-leg paths: each path, and the occlusion ray from the radar to its target (arrays, as Embree takes them).
  struct AsymPath {
    int bounce;             // index into the bounce arrays
    double gain, range;     // gain as add() takes it, apparent range [m]
    std::uint64_t target;   // the target's patch key (geometric speckle)
  };
  std::vector<AsymPath> asym;
  std::vector<Eigen::Vector3f> asym_origin, asym_dir;
  std::vector<float> asym_max;
  std::vector<int> asym_group;
  std::vector<std::uint8_t> asym_blocked;  // 1: the target does not see the radar
  void resize_paths(std::size_t n) {
    asym.resize(n);
    asym_origin.resize(n);
    asym_dir.resize(n);
    asym_max.resize(n);
    asym_group.resize(n);
  }
  std::vector<RayHit> bounce_hits;
  std::vector<PendingReturn> pending;  // returns whose phasors are summed into their cells in batches
  std::vector<std::uint64_t> noise_bits;  // every cell's receiver-noise draws, in the cells' order
  std::vector<float> noise_re, noise_im;
};

// Normalised |array factor| of an n-element uniform azimuth row (the BOOST's 8, the AOP's 4) at spatial-frequency
// offset dw.
float array_factor(float dw, int n = kAz) {
  const float s = std::sin(static_cast<float>(kPi) * dw * 0.5f);
  if (std::fabs(s) < 1e-6f) return 1.0f;
  return std::fabs(std::sin(static_cast<float>(kPi) * dw * static_cast<float>(n) * 0.5f) / (static_cast<float>(n) * s));
}

// std::lround without the library call (baseline x86-64 has no rounding instruction): truncate, then step away from
// zero where the remainder, exact in double, is half or more. The same result for every |x| < 2^52.
inline long round_half_away(double x) {
  long r = static_cast<long>(x);
  const double rest = x - static_cast<double>(r);
  if (rest >= 0.5)
    ++r;
  else if (rest <= -0.5)
    --r;
  return r;
}

// Complex product without the C99 Annex G recovery of infinities (std::complex's operator* tests every
// product for NaN and may call __mulsc3): nothing here is infinite.
inline cf mul(cf a, cf b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

constexpr int kBatch = 8;  // returns whose phasors accumulate_pending() computes together

// mul() lane by lane over a batch: out = a * b, the same two expressions per lane.
inline void mul_lanes(const float* ar, const float* ai, const float* br, const float* bi, float* out_r, float* out_i) {
  for (int j = 0; j < kBatch; ++j) {
    const float r = ar[j] * br[j] - ai[j] * bi[j], i = ar[j] * bi[j] + ai[j] * br[j];
    out_r[j] = r, out_i[j] = i;
  }
}

// The phase steps' arguments [rad] of a return from u (radar frame): along the azimuth array (TI x is -y) and to
// the elevated row; the steering phasors are their cosines and sines.
inline float step_x_arg(const Eigen::Vector3f& u) {
  return static_cast<float>(kPi) * -u.y();
}
inline float el_phase_arg(const Eigen::Vector3f& u) {
  return static_cast<float>(kPi) * u.z();
}

}  // namespace

RadarSimulator::Steering RadarSimulator::steering(const Eigen::Vector3f& u) {
  Steering st;
  float s, c;
  fast::sincos(step_x_arg(u), s, c);
  st.step_x = {c, s};
  fast::sincos(el_phase_arg(u), s, c);
  st.el_phase = {c, s};
  return st;
}

// Every return's phasors on every virtual antenna, summed into its cells in the order the returns came. A batch of
// kBatch returns at a time, lane by lane: the carrier's and the phase steps' sines and cosines, then the steering
// vectors, each the same float operations as for one return alone (so the same sums), but independent across the
// batch, so they vectorise and their multiply chains overlap.
namespace {

// `grid`: the AOP's antennas at `array`'s columns and rows, else the BOOST's rows. Built for AVX2 as well as the
// baseline, chosen at run time: AVX2 without FMA computes each lane as SSE2 does, so the bytes do not change.
__attribute__((target_clones("avx2", "default"))) void accumulate_pending(const std::vector<PendingReturn>& pending,
                                                                          std::vector<Cell>& cells, bool grid,
                                                                          const VirtualArray& array) {
  for (std::size_t b0 = 0; b0 < pending.size(); b0 += kBatch) {
    const int m = static_cast<int>(std::min<std::size_t>(kBatch, pending.size() - b0));
    const PendingReturn* p = pending.data() + b0;
    float ph[kBatch] = {}, ax[kBatch] = {}, ae[kBatch] = {}, amp[kBatch] = {};
    for (int j = 0; j < m; ++j) ph[j] = p[j].phase, ax[j] = p[j].arg_x, ae[j] = p[j].arg_el, amp[j] = p[j].amp;
    float sn[kBatch], cs[kBatch], sxr[kBatch], sxi[kBatch], ser[kBatch], sei[kBatch];
    for (int j = 0; j < kBatch; ++j) {
      fast::sincos(ph[j], sn[j], cs[j]);
      fast::sincos(ax[j], sxi[j], sxr[j]);
      fast::sincos(ae[j], sei[j], ser[j]);
    }
    for (int j = 0; j < m; ++j)
      if (p[j].steered) {
        sxr[j] = p[j].step_x.real(), sxi[j] = p[j].step_x.imag();
        ser[j] = p[j].el_phase.real(), sei[j] = p[j].el_phase.imag();
      }
    // steer[n] per lane, real and imaginary parts apart.
    float re[kAnt][kBatch], im[kAnt][kBatch];
    float br[kBatch], bi[kBatch];  // the carrier phasor times the amplitude
    for (int j = 0; j < kBatch; ++j) br[j] = amp[j] * cs[j], bi[j] = amp[j] * sn[j];
    if (grid) {
      // Each antenna at its column and row: mul(base, mul(px[column], pz[row])), the phase steps' powers 0..3.
      float pxr[4][kBatch], pxi[4][kBatch], pzr[4][kBatch], pzi[4][kBatch];
      for (int j = 0; j < kBatch; ++j) {
        pxr[0][j] = 1.0f, pxi[0][j] = 0.0f, pzr[0][j] = 1.0f, pzi[0][j] = 0.0f;
        pxr[1][j] = sxr[j], pxi[1][j] = sxi[j], pzr[1][j] = ser[j], pzi[1][j] = sei[j];
      }
      mul_lanes(sxr, sxi, sxr, sxi, pxr[2], pxi[2]);
      mul_lanes(ser, sei, ser, sei, pzr[2], pzi[2]);
      mul_lanes(pxr[2], pxi[2], sxr, sxi, pxr[3], pxi[3]);
      mul_lanes(pzr[2], pzi[2], ser, sei, pzr[3], pzi[3]);
      for (int n = 0; n < kAnt; ++n) {
        const VirtualAntenna& a = array.antennas[static_cast<std::size_t>(n)];
        float qr[kBatch], qi[kBatch];
        mul_lanes(pxr[a.az], pxi[a.az], pzr[a.el], pzi[a.el], qr, qi);
        mul_lanes(br, bi, qr, qi, re[n], im[n]);
      }
    } else {
      // The azimuth row by repeated steps from the carrier, the elevated row one step up from antennas 2..5.
      for (int j = 0; j < kBatch; ++j) re[0][j] = br[j], im[0][j] = bi[j];
      for (int n = 1; n < kAz; ++n) mul_lanes(re[n - 1], im[n - 1], sxr, sxi, re[n], im[n]);
      for (int n = 0; n < kEl; ++n) mul_lanes(re[2 + n], im[2 + n], ser, sei, re[kAz + n], im[kAz + n]);
    }
    for (int j = 0; j < m; ++j) {
      // The lane's steering vector as the cells hold theirs (real, imaginary, antenna by antenna), so the
      // multiply-adds below run over plain floats: x += w * steer, part by part, as the complex sum does it.
      float lane[2 * kAnt];
      for (int n = 0; n < kAnt; ++n) lane[2 * n] = re[n][j], lane[2 * n + 1] = im[n][j];
      for (int s = 0; s < 2; ++s) {
        if (p[j].cell[s] < 0) continue;
        float* x = reinterpret_cast<float*>(cells[static_cast<std::size_t>(p[j].cell[s])].x);
        const float w = p[j].w[s];
        for (int k = 0; k < 2 * kAnt; ++k) x[k] += lane[k] * w;
      }
    }
  }
}

// A ray's packet group (RayCaster::cast_many): the surface it leaves or heads for, and its direction's octant.
inline int ray_group(int object, const Eigen::Vector3f& d) {
  return object * 8 + (d.x() > 0.0f ? 1 : 0) + (d.y() > 0.0f ? 2 : 0) + (d.z() > 0.0f ? 4 : 0);
}

float wrap_w(float w) {
  while (w >= 1.0f) w -= 2.0f;
  while (w < -1.0f) w += 2.0f;
  return w;
}

}  // namespace

RadarSimulator::Shading RadarSimulator::shading(const Material& m) {
  Shading sh;
  const float r = static_cast<float>(std::max(m.roughness_deg, 0.5) * kPi / 180);
  sh.lobe = 1.0f / (2.0f * r * r);
  sh.diffuse = (1.0f - static_cast<float>(m.specular)) * static_cast<float>(m.reflectivity);
  sh.specular = static_cast<float>(m.specular);
  sh.diffuse_d = (1.0 - m.specular) * m.reflectivity;
  sh.specular_d = m.specular;
  sh.height_term = 4.0 * kPi * m.roughness_mm * 1e-3;
  sh.bounce_rough = static_cast<float>(m.roughness_deg * kPi / 180);
  return sh;
}

RadarSimulator::RadarSimulator(const Scene& scene, const RayCaster& caster, const RadarConfig& cfg,
                               const RadarSimConfig& config, std::uint64_t seed)
    : scene_(scene), caster_(caster), cfg_(cfg), derived_(derive(cfg)), config_(config), seed_(seed) {
  if (config_.ray_step_az_deg <= 0.0 || config_.ray_step_el_deg <= 0.0) throw Error("radar sim: ray steps must be > 0");
  force_baseline_isa(false);
  if (config_.array == ArrayBoard::kIwr6843Aop) {
    grid_ = true;
    array_ = virtual_array(config_.array, cfg);  // throws unless the .cfg runs the 3 TX x 4 RX it needs
    if (array_.columns > 4 || array_.rows > 4) throw Error("radar sim: the grid's angle FFTs take at most 4 x 4");
  } else if (derived_.num_azimuth_antennas != kAz) {
    throw Error("radar sim: " + cfg.name + " uses " + std::to_string(derived_.num_azimuth_antennas) +
                " azimuth virtual antennas; the simulator models the AWR1843BOOST's 8 (TX1 and TX3 with 4 RX)");
  }
  // aoaFovCfg angles are TI's: azimuth positive to the right. Ours is positive to the left.
  const double az_lo = std::max(-config_.fov_az_deg / 2, -cfg.aoa_az_max_deg);
  const double az_hi = std::min(config_.fov_az_deg / 2, -cfg.aoa_az_min_deg);
  const double el_lo = std::max(-config_.fov_el_deg / 2, cfg.aoa_el_min_deg);
  const double el_hi = std::min(config_.fov_el_deg / 2, cfg.aoa_el_max_deg);
  const double d_az = config_.ray_step_az_deg * kPi / 180, d_el = config_.ray_step_el_deg * kPi / 180;
  const double half_az = config_.beamwidth_az_deg / 2, half_el = config_.beamwidth_el_deg / 2;
  for (double el = el_lo + config_.ray_step_el_deg / 2; el < el_hi; el += config_.ray_step_el_deg) {
    for (double az = az_lo + config_.ray_step_az_deg / 2; az < az_hi; az += config_.ray_step_az_deg) {
      const double a = az * kPi / 180, e = el * kPi / 180;
      directions_.emplace_back(static_cast<float>(std::cos(e) * std::cos(a)),
                               static_cast<float>(std::cos(e) * std::sin(a)), static_cast<float>(std::sin(e)));
      // One-way -3 dB at half the beamwidth: two-way gain 10^(-0.6 q) with q the normalised squared angle.
      const double q = (az / half_az) * (az / half_az) + (el / half_el) * (el / half_el);
      ray_two_way_.push_back(std::pow(10.0, -0.6 * q));
      ray_gain_.push_back(static_cast<float>(ray_two_way_.back() * d_az * d_el * std::cos(e)));
      ray_steering_.push_back(steering(directions_.back()));
    }
  }
  for (std::size_t o = 0; o < scene_.objects.size(); ++o) {
    patch_seed_.push_back(derive_seed(seed_, 0x5EC0000ULL + static_cast<std::uint64_t>(o + 1)));
    object_shading_.push_back(shading(scene_.materials[scene_.objects[o].material]));
  }
  for (const Material& m : scene_.materials) {
    const double r = std::max(m.roughness_deg, 0.5) * kPi / 180;
    max_backscatter_ = std::max(max_backscatter_, (1.0 - m.specular) * m.reflectivity + m.specular / (2 * r * r));
  }
  cfar_.thr_r = cfg.cfar_range.present ? cfg.cfar_range.threshold_db : 15.0;
  cfar_.thr_d = cfg.cfar_doppler.present ? cfg.cfar_doppler.threshold_db : 15.0;
  cfar_.wr = cfg.cfar_range.present ? cfg.cfar_range.window : 8;
  cfar_.gr = cfg.cfar_range.present ? cfg.cfar_range.guard : 4;
  cfar_.wd = cfg.cfar_doppler.present ? cfg.cfar_doppler.window : 4;
  cfar_.gd = cfg.cfar_doppler.present ? cfg.cfar_doppler.guard : 2;
  cfar_.mode_r = cfg.cfar_range.present ? cfg.cfar_range.mode : 2;
  cfar_.group_r = !cfg.cfar_range.present || cfg.cfar_range.peak_grouping;
  cfar_.group_d = !cfg.cfar_doppler.present || cfg.cfar_doppler.peak_grouping;
  if (config_.phenomena.false_alarms && config_.false_alarm_model == FalseAlarmModel::kCfar) {
    // A noise cell can pass only if it clears both thresholds over its window means, which sit at the
    // noise mean within +-0.6 dB (1 sd of a mean of 8; CASO's lesser window 0.3 dB lower on average):
    // 3 dB under the larger threshold loses none that could pass.
    fa_tail_ = NoiseTailSampler(NoiseDetectionValue(kAnt),
                                NoiseDetectionValue::mean_db() + std::max(cfar_.thr_r, cfar_.thr_d) - 3.0);
    const double res = derived_.range_resolution_m, v_res = derived_.radial_velocity_resolution_mps;
    const double max_range = std::min(derived_.max_range_usable_m, cfg.cfar_range_max_m);
    fa_rb_[0] = std::max(0, static_cast<int>(std::ceil((cfg.cfar_range_min_m + cfg.range_phase_comp.range_bias_m) / res)));
    fa_rb_[1] = std::min(derived_.num_range_bins - 1,
                         static_cast<int>(std::floor((max_range + cfg.range_phase_comp.range_bias_m) / res)));
    const int half = derived_.num_doppler_bins / 2;
    fa_db_[0] = std::max(-half, static_cast<int>(std::ceil(cfg.cfar_vel_min_mps / v_res - 1e-9)));
    fa_db_[1] = std::min(half - 1, static_cast<int>(std::floor(cfg.cfar_vel_max_mps / v_res + 1e-9)));
    const double cells = std::max(0, fa_rb_[1] - fa_rb_[0] + 1) * static_cast<double>(std::max(0, fa_db_[1] - fa_db_[0] + 1));
    fa_rate_ = cells * fa_tail_.probability();
  }
  // Twiddles of the zero-padded azimuth DFT: bin k looks at spatial frequency w_k = 2k/64 (wrapped to [-1, 1)).
  for (int k = 0; k < kAngleFft; ++k) {
    const double w = (k < kAngleFft / 2 ? k : k - kAngleFft) * 2.0 / kAngleFft;
    for (int n = 0; n < kAz; ++n) twiddle_[k][n] = std::polar(1.0f, static_cast<float>(-kPi * w * n));
  }
  // The device's phase mismatch belongs to the radar, not to the run: a device seed fixes it across runs.
  Rng rng(derive_seed(device_seed_of(config_, seed_), 201));
  for (int n = 0; n < kAnt; ++n) {
    mismatch_[n] = std::polar(1.0f, static_cast<float>(rng.normal(config_.array_phase_error_deg * kPi / 180)));
    if (grid_) mismatch_[n] *= static_cast<float>(array_.antennas[static_cast<std::size_t>(n)].polarity);
    // The chip multiplies each antenna's samples by its coefficient; applied here to the signal, which
    // differs from scaling signal and noise alike only by the coefficients' departure from unit magnitude.
    calibration_[n] = mismatch_[n] * cf(cfg_.range_phase_comp.coefficients[static_cast<std::size_t>(n)]);
  }
  // The near-field returns belong to the device too (its leakage, its mount): drawn from its seed, half of
  // them within 10 deg of boresight (leakage), the rest across the field of view (mount edges, radome).
  Rng near(derive_seed(device_seed_of(config_, seed_), 202));
  for (int i = 0; config_.phenomena.near_field && i < config_.near_field_returns; ++i) {
    const double az = (i % 2 ? near.uniform(az_lo, az_hi) : near.uniform(-10.0, 10.0)) * kPi / 180;
    const double el = near.uniform(el_lo, el_hi) * kPi / 180;
    NearFieldReturn r;
    r.u = Eigen::Vector3f(static_cast<float>(std::cos(el) * std::cos(az)), static_cast<float>(std::cos(el) * std::sin(az)),
                          static_cast<float>(std::sin(el)));
    r.range_m = near.uniform(config_.near_field_min_m, config_.near_field_max_m);
    r.snr = std::pow(10.0, (config_.near_field_snr_db + near.uniform(-6.0, 6.0)) / 10.0);
    near_field_.push_back(r);
  }
}

RadarFrame RadarSimulator::simulate(TimeNs t, std::uint64_t frame, const Eigen::Isometry3d& T_world_radar,
                                    const Eigen::Vector3d& v_radar, std::uint64_t stream,
                                    ZeroDopplerProfile* zero_doppler, const std::vector<WalkerPose>* walkers,
                                    RadarSimTimings* timings) const {
  return avx2_ ? simulate_avx2(t, frame, T_world_radar, v_radar, stream, zero_doppler, walkers, timings)
               : simulate_baseline(t, frame, T_world_radar, v_radar, stream, zero_doppler, walkers, timings);
}

void RadarSimulator::force_baseline_isa(bool force) {
  __builtin_cpu_init();  // a simulator built during static initialisation may run before libgcc's own call
  avx2_ = !force && __builtin_cpu_supports("avx2");
}

bool RadarSimulator::uses_avx2() const {
  return avx2_;
}

#define MRIO_FRAME_FN simulate_baseline
#include "sim/radar_frame.inc"
#undef MRIO_FRAME_FN

// The same body for AVX2 (without FMA: no contraction, so every operation rounds as the baseline's does).
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
#define MRIO_FRAME_FN simulate_avx2
#include "sim/radar_frame.inc"
#undef MRIO_FRAME_FN
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

}  // namespace mrio::sim
