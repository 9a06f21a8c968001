// mrio import-tlv: a TI visualizer data-port recording (.dat) into a dataset folder.
#include <cstdio>
#include <memory>

#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "estimator/radar_config.hpp"
#include "hardware/tlv.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

Runner register_import_tlv(CLI::App& app) {
  struct Options {
    std::string file, out, cfg;
    double frame_rate_hz = 10.0;
    double start_time_s = 0.0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("import-tlv", "Import a TI data-port recording (.dat) as a dataset folder");
  cmd->add_option("FILE", opt->file, "TLV byte stream, e.g. a TI visualizer 'processed stream' .dat")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output dataset folder")->required();
  cmd->add_option("--cfg", opt->cfg, "The .cfg the chip ran (gives the frame rate and the radar summary)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--frame-rate", opt->frame_rate_hz, "Frame rate when no --cfg is given [Hz]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--start-time", opt->start_time_s, "Time of the first frame [s] (the file holds no host time)")
      ->capture_default_str();
  return [opt]() {
    Dataset ds;
    ds.info.source = "recording";
    double rate = opt->frame_rate_hz;
    if (!opt->cfg.empty()) {
      const RadarConfig cfg = read_radar_cfg(opt->cfg);
      ds.info.radar = summarize(cfg, "TI mmWave (from .cfg)");
      rate = ds.info.radar.frame_rate_hz;
    } else {
      ds.info.radar.frame_rate_hz = rate;
    }
    ds.info.imu = {0.0, 0.0, 0.0, 0.0, 0.0};
    hw::TlvParserStats st;
    std::vector<std::string> errors;
    const auto frames = hw::parse_tlv_stream(hw::read_binary_file(opt->file), &st, &errors);
    for (const auto& e : errors) std::fprintf(stderr, "%s: %s\n", opt->file.c_str(), e.c_str());
    if (frames.empty()) throw Error(opt->file + ": no TLV frame found");
    // Host time from the frame number (the recording has none): gaps in numbering keep their time.
    const std::uint32_t first = frames.front().header.frame_number;
    for (const auto& f : frames) {
      const double t = opt->start_time_s + (f.header.frame_number - first) / rate;
      ds.radar.push_back(hw::to_radar_scan(f, seconds_to_ns(t)));
    }
    ds.info.provenance = {{"tool", "mrio import-tlv 0.1.0"},
                          {"source_file", opt->file},
                          {"platform", std::to_string(frames.front().header.platform)},
                          {"time", "frame number / frame rate (the stream carries no host time)"}};
    write_dataset(opt->out, ds);
    std::size_t points = 0;
    for (const auto& s : ds.radar) points += s.detections.size();
    std::printf("%s: %zu frames (%u-%u), %zu points, %llu bad frames dropped, %llu bytes skipped, %llu frame gaps\n",
                opt->file.c_str(), frames.size(), first, frames.back().header.frame_number, points,
                static_cast<unsigned long long>(st.bad_frames), static_cast<unsigned long long>(st.skipped_bytes),
                static_cast<unsigned long long>(st.frame_gaps));
    std::printf("wrote %s\n", opt->out.c_str());
    return 0;
  };
}

}  // namespace mrio::cli
