#include "estimator/radar_config.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio {

namespace {
// The mmWave front end holds 512 chirp configurations (chirpCfg startIdx/endIdx 0..511).
constexpr int kMaxChirpIndex = 511;
}  // namespace

namespace {

// Commands of the SDK 3.x out-of-box demo that carry nothing the simulator models; accepted by name.
const std::set<std::string> kAcceptedCommands = {
    "sensorStop",    "flushCfg",        "dfeDataOutputMode", "adcCfg",         "adcbufCfg",
    "lowPower",      "calibDcRangeSig", "lvdsStreamCfg",     "CQRxSatMonitor", "CQSigImgMonitor",
    "analogMonitor", "calibData",       "sensorStart",       "bpmCfg",         "idlePowerDown",
};

class CfgParser {
 public:
  CfgParser(LineReader& reader, RadarConfig& cfg) : r_(reader), cfg_(cfg) {}

  void run(bool cross_checks = true) {
    std::string raw;
    while (r_.next(raw)) {
      std::string_view line = trim(raw);
      if (line.empty() || line.front() == '%') continue;
      // Trailing comments after a command are tolerated by the firmware's console too.
      if (auto pct = line.find('%'); pct != std::string_view::npos) line = trim(line.substr(0, pct));
      args_ = split_whitespace(line);
      cfg_.commands.push_back({static_cast<int>(r_.line_number()), std::string(line)});
      command(std::string(args_[0]));
    }
    if (cross_checks) finish();
  }

 private:
  void expect_args(std::size_t n, const char* usage) {
    if (args_.size() - 1 != n) {
      r_.fail(std::string(args_[0]) + ": expected " + std::to_string(n) + " arguments (" + usage + "), found " +
              std::to_string(args_.size() - 1));
    }
  }
  double num(std::size_t i, const char* what) { return r_.parse_double(args_[i], what); }
  int integer(std::size_t i, const char* what) {
    const double v = num(i, what);
    if (v != std::floor(v))
      r_.fail(std::string(args_[0]) + ": " + what + " must be an integer, got " + format_double(v));
    // Converting a double outside int's range is undefined behaviour: refuse it first.
    if (std::abs(v) > 2147483647.0) r_.fail(std::string(args_[0]) + ": " + what + " " + format_double(v) + " is out of range");
    return static_cast<int>(v);
  }
  void check_subframe(std::size_t i) {
    const int sf = integer(i, "subFrameIdx");
    if (sf != -1 && sf != 0)
      r_.fail(std::string(args_[0]) + ": subframe " + std::to_string(sf) +
              " (advanced frame configurations are not supported; use -1)");
  }

  void command(const std::string& c) {
    if (c == "channelCfg") {
      expect_args(3, "rxChannelEn txChannelEn cascading");
      cfg_.rx_mask = static_cast<std::uint32_t>(integer(1, "rxChannelEn"));
      cfg_.tx_mask = static_cast<std::uint32_t>(integer(2, "txChannelEn"));
      if (cfg_.rx_mask == 0 || cfg_.rx_mask > 15)
        r_.fail("channelCfg: rx mask " + std::to_string(cfg_.rx_mask) + " not in 1..15");
      if (cfg_.tx_mask == 0 || cfg_.tx_mask > 7)
        r_.fail("channelCfg: tx mask " + std::to_string(cfg_.tx_mask) + " not in 1..7");
      if (integer(3, "cascading") != 0) r_.fail("channelCfg: cascading must be 0 on a single chip");
      seen_.insert(c);
    } else if (c == "profileCfg") {
      expect_args(14,
                  "profileId startFreq idleTime adcStartTime rampEndTime txOutPower txPhaseShifter "
                  "freqSlopeConst txStartTime numAdcSamples digOutSampleRate hpfCornerFreq1 hpfCornerFreq2 rxGain");
      if (seen_.count(c)) r_.fail("profileCfg: more than one profile is not supported");
      ProfileCfg& p = cfg_.profile;
      p.id = integer(1, "profileId");
      p.start_freq_ghz = num(2, "startFreq");
      p.idle_time_us = num(3, "idleTime");
      p.adc_start_time_us = num(4, "adcStartTime");
      p.ramp_end_time_us = num(5, "rampEndTime");
      p.tx_out_power = num(6, "txOutPower");
      p.tx_phase_shifter = num(7, "txPhaseShifter");
      p.freq_slope_mhz_per_us = num(8, "freqSlopeConst");
      p.tx_start_time_us = num(9, "txStartTime");
      p.num_adc_samples = integer(10, "numAdcSamples");
      p.dig_out_sample_rate_ksps = num(11, "digOutSampleRate");
      p.hpf1 = integer(12, "hpfCornerFreq1");
      p.hpf2 = integer(13, "hpfCornerFreq2");
      p.rx_gain_db = num(14, "rxGain");
      // The xWR18xx chips sweep 76-81 GHz, the xWR68xx (IWR6843, its AOP) 60-64 GHz.
      const bool band_60 = p.start_freq_ghz >= 60.0 && p.start_freq_ghz <= 64.0;
      const double band_top_ghz = band_60 ? 64.0 : 81.0;
      if (!band_60 && (p.start_freq_ghz < 76.0 || p.start_freq_ghz > 81.0))
        r_.fail("profileCfg: start frequency " + format_double(p.start_freq_ghz) +
                " GHz outside the 76-81 GHz (xWR18xx) and 60-64 GHz (xWR68xx) bands");
      if (p.freq_slope_mhz_per_us <= 0.0) r_.fail("profileCfg: frequency slope must be positive");
      if (p.num_adc_samples < 2) r_.fail("profileCfg: numAdcSamples must be at least 2");
      if (p.dig_out_sample_rate_ksps <= 0.0) r_.fail("profileCfg: digOutSampleRate must be positive");
      if (p.idle_time_us < 0.0 || p.ramp_end_time_us <= 0.0 || p.adc_start_time_us < 0.0)
        r_.fail("profileCfg: times must be non-negative");
      const double adc_end_us = p.adc_start_time_us + 1000.0 * p.num_adc_samples / p.dig_out_sample_rate_ksps;
      if (adc_end_us > p.ramp_end_time_us) {
        r_.fail("profileCfg: sampling ends at " + format_double(adc_end_us) + " us, after the ramp ends at " +
                format_double(p.ramp_end_time_us) + " us");
      }
      const double stop_ghz = p.start_freq_ghz + p.freq_slope_mhz_per_us * p.ramp_end_time_us * 1e-3;
      if (stop_ghz > band_top_ghz + 1e-9)
        r_.fail("profileCfg: ramp ends at " + format_double(stop_ghz) + " GHz, above " + format_double(band_top_ghz) +
                " GHz");
      seen_.insert(c);
    } else if (c == "chirpCfg") {
      expect_args(8, "startIdx endIdx profileId startFreqVar freqSlopeVar idleTimeVar adcStartTimeVar txEnable");
      ChirpCfg ch;
      ch.start = integer(1, "startIdx");
      ch.end = integer(2, "endIdx");
      ch.profile = integer(3, "profileId");
      ch.tx_mask = static_cast<std::uint32_t>(integer(8, "txEnable"));
      if (ch.end < ch.start || ch.start < 0) r_.fail("chirpCfg: end index before start index");
      if (ch.end > kMaxChirpIndex)
        r_.fail("chirpCfg: endIdx " + std::to_string(ch.end) + " beyond the chip's " + std::to_string(kMaxChirpIndex + 1) +
                " chirp configurations (0.." + std::to_string(kMaxChirpIndex) + ")");
      chirp_lines_.push_back(static_cast<int>(r_.line_number()));
      cfg_.chirps.push_back(ch);
      seen_.insert(c);
    } else if (c == "frameCfg") {
      expect_args(7, "chirpStartIdx chirpEndIdx numLoops numFrames framePeriodicity triggerSelect frameTriggerDelay");
      FrameCfg& f = cfg_.frame;
      f.chirp_start = integer(1, "chirpStartIdx");
      f.chirp_end = integer(2, "chirpEndIdx");
      f.num_loops = integer(3, "numLoops");
      f.num_frames = integer(4, "numFrames");
      f.periodicity_ms = num(5, "framePeriodicity");
      f.trigger = integer(6, "triggerSelect");
      f.delay_ms = num(7, "frameTriggerDelay");
      if (f.chirp_end < f.chirp_start) r_.fail("frameCfg: chirpEndIdx before chirpStartIdx");
      if (f.chirp_start < 0 || f.chirp_end > kMaxChirpIndex)
        r_.fail("frameCfg: chirp indices must be in 0.." + std::to_string(kMaxChirpIndex));
      if (f.num_loops < 1 || f.num_loops > 255) r_.fail("frameCfg: numLoops must be in 1..255");
      if (f.periodicity_ms <= 0.0) r_.fail("frameCfg: framePeriodicity must be positive");
      frame_line_ = static_cast<int>(r_.line_number());
      seen_.insert(c);
    } else if (c == "cfarCfg") {
      expect_args(9,
                  "subFrameIdx procDirection mode winLen guardLen noiseDiv cyclicMode thresholdScale peakGroupingEn");
      check_subframe(1);
      const int dir = integer(2, "procDirection");
      if (dir != 0 && dir != 1) r_.fail("cfarCfg: procDirection must be 0 (range) or 1 (Doppler)");
      CfarCfg& cf = dir == 0 ? cfg_.cfar_range : cfg_.cfar_doppler;
      cf.present = true;
      cf.mode = integer(3, "mode");
      if (cf.mode < 0 || cf.mode > 2) r_.fail("cfarCfg: mode must be 0 (CA), 1 (CAGO) or 2 (CASO)");
      cf.window = integer(4, "winLen");
      cf.guard = integer(5, "guardLen");
      cf.noise_div = integer(6, "noiseDiv");
      cf.cyclic = integer(7, "cyclicMode");
      cf.threshold_db = num(8, "thresholdScale");
      cf.peak_grouping = integer(9, "peakGroupingEn") != 0;
      if (cf.threshold_db < 0.0 || cf.threshold_db > 100.0) r_.fail("cfarCfg: threshold must be in 0..100 dB");
    } else if (c == "guiMonitor") {
      expect_args(
          7, "subFrameIdx detectedObjects logMagRange noiseProfile rangeAzimuthHeatMap rangeDopplerHeatMap statsInfo");
      check_subframe(1);
      cfg_.gui_detected_objects = integer(2, "detectedObjects");
      if (cfg_.gui_detected_objects < 0 || cfg_.gui_detected_objects > 2)
        r_.fail("guiMonitor: detectedObjects must be 0, 1 or 2");
    } else if (c == "aoaFovCfg") {
      expect_args(5, "subFrameIdx minAzimuthDeg maxAzimuthDeg minElevationDeg maxElevationDeg");
      check_subframe(1);
      cfg_.aoa_az_min_deg = num(2, "minAzimuthDeg");
      cfg_.aoa_az_max_deg = num(3, "maxAzimuthDeg");
      cfg_.aoa_el_min_deg = num(4, "minElevationDeg");
      cfg_.aoa_el_max_deg = num(5, "maxElevationDeg");
      if (cfg_.aoa_az_min_deg >= cfg_.aoa_az_max_deg || cfg_.aoa_el_min_deg >= cfg_.aoa_el_max_deg ||
          cfg_.aoa_az_min_deg < -90 || cfg_.aoa_az_max_deg > 90 || cfg_.aoa_el_min_deg < -90 ||
          cfg_.aoa_el_max_deg > 90)
        r_.fail("aoaFovCfg: need -90 <= min < max <= 90 degrees for azimuth and elevation");
    } else if (c == "cfarFovCfg") {
      expect_args(4, "subFrameIdx procDirection min max");
      check_subframe(1);
      const int dir = integer(2, "procDirection");
      const double lo = num(3, "min"), hi = num(4, "max");
      if (lo >= hi) r_.fail("cfarFovCfg: min must be below max");
      if (dir == 0) {
        cfg_.cfar_range_min_m = lo;
        cfg_.cfar_range_max_m = hi;
      } else if (dir == 1) {
        cfg_.cfar_vel_min_mps = lo;
        cfg_.cfar_vel_max_mps = hi;
      } else {
        r_.fail("cfarFovCfg: procDirection must be 0 (range) or 1 (Doppler)");
      }
    } else if (c == "clutterRemoval") {
      expect_args(2, "subFrameIdx enabled");
      check_subframe(1);
      cfg_.clutter_removal = integer(2, "enabled") != 0;
    } else if (c == "multiObjBeamForming") {
      expect_args(3, "subFrameIdx enabled threshold");
      check_subframe(1);
      cfg_.multi_obj_beamforming = integer(2, "enabled") != 0;
      cfg_.multi_obj_threshold = num(3, "threshold");
    } else if (c == "extendedMaxVelocity") {
      expect_args(2, "subFrameIdx enabled");
      check_subframe(1);
      cfg_.extended_max_velocity = integer(2, "enabled") != 0;
    } else if (c == "compRangeBiasAndRxChanPhase") {
      expect_args(1 + 2 * kCompVirtualAntennas, "rangeBias then Re Im for each of the 12 virtual antennas");
      RangePhaseCompCfg& comp = cfg_.range_phase_comp;
      comp.range_bias_m = num(1, "rangeBias");
      for (int k = 0; k < kCompVirtualAntennas; ++k) {
        const double re = num(2 + 2 * k, "Re"), im = num(3 + 2 * k, "Im");
        // The chip holds the coefficients in Q15: magnitudes above 1 do not fit, 0 silences the antenna.
        if (std::fabs(re) > 1.0 || std::fabs(im) > 1.0)
          r_.fail("compRangeBiasAndRxChanPhase: coefficient of virtual antenna " + std::to_string(k) +
                  " outside -1..1 (Q15)");
        if (std::hypot(re, im) < 1e-4)
          r_.fail("compRangeBiasAndRxChanPhase: coefficient of virtual antenna " + std::to_string(k) +
                  " is zero (the antenna would be switched off)");
        comp.coefficients[static_cast<std::size_t>(k)] = {re, im};
      }
      if (std::fabs(comp.range_bias_m) > 1.0)
        r_.fail("compRangeBiasAndRxChanPhase: range bias " + format_double(comp.range_bias_m) + " m is implausible");
    } else if (c == "measureRangeBiasAndRxChanPhase") {
      expect_args(3, "enabled targetDistance searchWin");
      MeasureRangePhaseCfg& m = cfg_.measure_range_phase;
      m.enabled = integer(1, "enabled") != 0;
      m.target_distance_m = num(2, "targetDistance");
      m.search_window_m = num(3, "searchWin");
      if (m.target_distance_m <= 0.0 || m.search_window_m <= 0.0)
        r_.fail("measureRangeBiasAndRxChanPhase: targetDistance and searchWin must be positive");
    } else if (c == "advFrameCfg" || c == "subFrameCfg") {
      r_.fail(c + ": advanced (multi-subframe) frame configurations are not supported");
    } else if (!kAcceptedCommands.count(c)) {
      r_.fail("unknown command '" + c + "' (not an mmWave SDK 3.x CLI command)");
    }
  }

  void finish() {
    for (const char* req : {"channelCfg", "profileCfg", "chirpCfg", "frameCfg"}) {
      if (!seen_.count(req)) throw ParseError(r_.name(), 0, std::string("missing required command '") + req + "'");
    }
    // Every chirp of the frame must be defined exactly once, use the profile, and fire enabled TX only.
    std::map<int, std::size_t> owner;
    for (std::size_t k = 0; k < cfg_.chirps.size(); ++k) {
      const ChirpCfg& ch = cfg_.chirps[k];
      for (int i = ch.start; i <= ch.end; ++i) {
        if (owner.count(i))
          throw ParseError(r_.name(), chirp_lines_[k], "chirpCfg: chirp " + std::to_string(i) + " defined twice");
        owner[i] = k;
      }
      if (ch.profile != cfg_.profile.id)
        throw ParseError(r_.name(), chirp_lines_[k],
                         "chirpCfg: profile " + std::to_string(ch.profile) + " is not defined");
      if ((ch.tx_mask & ~cfg_.tx_mask) != 0 || ch.tx_mask == 0)
        throw ParseError(r_.name(), chirp_lines_[k],
                         "chirpCfg: TX mask " + std::to_string(ch.tx_mask) +
                             " uses antennas channelCfg does not enable (" + std::to_string(cfg_.tx_mask) + ")");
    }
    for (int i = cfg_.frame.chirp_start; i <= cfg_.frame.chirp_end; ++i) {
      if (!owner.count(i))
        throw ParseError(r_.name(), frame_line_, "frameCfg: chirp " + std::to_string(i) + " has no chirpCfg");
    }
  }

  LineReader& r_;
  RadarConfig& cfg_;
  std::vector<std::string_view> args_;
  std::set<std::string> seen_;
  std::vector<int> chirp_lines_;
  int frame_line_ = 0;
};

int next_pow2(int n) {
  return static_cast<int>(std::bit_ceil(static_cast<unsigned>(std::max(n, 1))));
}

}  // namespace

std::optional<std::string> check_cfg_command(const std::string& line) {
  std::istringstream in(line);
  LineReader reader(in, "cli");
  RadarConfig cfg;
  try {
    CfgParser(reader, cfg).run(false);
  } catch (const ParseError& e) {
    return e.reason();
  }
  return std::nullopt;
}

RadarConfig read_radar_cfg(std::istream& in, const std::string& name) {
  LineReader reader(in, name);
  RadarConfig cfg;
  cfg.name = name;
  CfgParser(reader, cfg).run();
  return cfg;
}

RadarConfig read_radar_cfg(const std::string& path) {
  LineReader reader(path);
  RadarConfig cfg;
  cfg.name = path;
  CfgParser(reader, cfg).run();
  return cfg;
}

std::string format_range_phase_comp(const RangePhaseCompCfg& comp) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5f", comp.range_bias_m);
  std::string line = std::string("compRangeBiasAndRxChanPhase ") + buf;
  for (const std::complex<double>& c : comp.coefficients) {
    std::snprintf(buf, sizeof buf, " %.5f %.5f", c.real(), c.imag());
    line += buf;
  }
  return line;
}

std::string replace_range_phase_comp(const std::string& cfg_text, const std::string& command) {
  std::istringstream in(cfg_text);
  std::string out, raw;
  bool done = false;
  while (std::getline(in, raw)) {
    const std::string_view line = trim(raw);
    const bool is_comp = line.starts_with("compRangeBiasAndRxChanPhase");
    if (!done && (is_comp || line.starts_with("sensorStart"))) {
      out += command + "\n";
      done = true;
      if (is_comp) continue;
    } else if (is_comp) {
      continue;  // a second one would override the first on the chip
    }
    out += raw + "\n";
  }
  if (!done) out += command + "\n";
  return out;
}

RadarDerived derive(const RadarConfig& c) {
  RadarDerived d;
  const ProfileCfg& p = c.profile;
  d.num_rx = std::popcount(c.rx_mask);
  d.num_tx = std::popcount(c.tx_mask);
  d.chirps_per_loop = c.frame.chirp_end - c.frame.chirp_start + 1;
  d.num_virtual_antennas = d.num_rx * d.chirps_per_loop;
  // On the BOOST, TX1 (bit 0) and TX3 (bit 2) form the azimuth array; TX2 (bit 1) is raised by lambda/2.
  int azimuth_tx = 0;
  for (int i = c.frame.chirp_start; i <= c.frame.chirp_end; ++i) {
    for (const auto& ch : c.chirps) {
      if (i >= ch.start && i <= ch.end) {
        if (ch.tx_mask & 0b101) ++azimuth_tx;
        if (ch.tx_mask & 0b010) d.has_elevation = true;
      }
    }
  }
  d.num_azimuth_antennas = d.num_rx * azimuth_tx;
  const double S = p.freq_slope_mhz_per_us * 1e12;  // Hz/s
  const double fs = p.dig_out_sample_rate_ksps * 1e3;
  const double Ns = p.num_adc_samples;
  const double f0 = p.start_freq_ghz * 1e9;
  d.bandwidth_adc_hz = S * Ns / fs;
  d.range_resolution_m = kSpeedOfLight * fs / (2.0 * S * Ns);
  d.max_range_m = kSpeedOfLight * fs / (2.0 * S);
  d.max_range_usable_m = 0.9 * d.max_range_m;
  d.chirp_time_s = (p.idle_time_us + p.ramp_end_time_us) * 1e-6;
  const double Ntx = d.chirps_per_loop, Nl = c.frame.num_loops;
  d.max_radial_velocity_mps = kSpeedOfLight / (4.0 * f0 * d.chirp_time_s * Ntx);
  d.radial_velocity_resolution_mps = kSpeedOfLight / (2.0 * f0 * d.chirp_time_s * Ntx * Nl);
  d.frame_rate_hz = 1000.0 / c.frame.periodicity_ms;
  d.active_frame_time_s = Ntx * Nl * d.chirp_time_s;
  d.num_range_bins = next_pow2(p.num_adc_samples);
  d.num_doppler_bins = next_pow2(c.frame.num_loops);
  d.azimuth_resolution_deg = d.num_azimuth_antennas > 0 ? 2.0 / d.num_azimuth_antennas * 57.29577951308232 : 180.0;
  d.cfar_threshold_db = c.cfar_range.present ? c.cfar_range.threshold_db : 15.0;
  d.wavelength_m = kSpeedOfLight / f0;
  return d;
}

RadarSummary summarize(const RadarConfig& c, const std::string& model) {
  const RadarDerived d = derive(c);
  RadarSummary s;
  s.model = model;
  const auto slash = c.name.find_last_of('/');
  s.config = slash == std::string::npos ? c.name : c.name.substr(slash + 1);
  s.frame_rate_hz = d.frame_rate_hz;
  s.range_resolution_m = d.range_resolution_m;
  s.max_range_m = std::min(d.max_range_usable_m, c.cfar_range_max_m);
  s.radial_velocity_resolution_mps = d.radial_velocity_resolution_mps;
  s.max_radial_velocity_mps = d.max_radial_velocity_mps;
  s.azimuth_fov_deg = c.aoa_az_max_deg - c.aoa_az_min_deg;
  s.elevation_fov_deg = d.has_elevation ? c.aoa_el_max_deg - c.aoa_el_min_deg : 0.0;
  return s;
}

}  // namespace mrio
