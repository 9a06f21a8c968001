// mrio import-rosbag: a ROS1 bag (ti_mmwave_rospkg PointCloud2 + sensor_msgs/Imu) into a dataset folder.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "hardware/rosbag_import.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

namespace {
void print_clock(const hw::TopicClock& c) {
  if (c.topic.empty()) return;
  std::printf("  %-36s %zu messages, %zu imported, %zu rejected, %zu out of order; ", c.topic.c_str(), c.messages,
              c.imported, c.rejected, c.reordered);
  if (c.stamps_kept) {
    std::printf("header stamps as they are, on the bag clock within %.0f ms already (jitter %.2f ms)\n",
                1e3 * hw::kSameClockTolerance_s, 1e3 * c.jitter_s);
  } else if (c.header_stamps) {
    std::printf("header stamps + %.6f s onto the bag clock (jitter %.2f ms)\n", c.header_to_bag_s, 1e3 * c.jitter_s);
  } else {
    std::printf("bag receive time (header stamps unset)\n");
  }
}
}  // namespace

Runner register_import_rosbag(CLI::App& app) {
  struct Options {
    hw::RosbagImportOptions in;
    std::string calib, imu_yaml, out;
    bool no_baro = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("import-rosbag", "Import a ROS1 bag (ti_mmwave_rospkg radar, IMU, barometer) as a dataset");
  cmd->add_option("BAG", opt->in.bag, "ROS1 bag file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--radar-topic", opt->in.radar_topic,
                  "sensor_msgs/PointCloud2 topic (x, y, z, intensity, velocity); default: the calibration's");
  cmd->add_option("--imu-topic", opt->in.imu_topic, "sensor_msgs/Imu topic; default: the calibration's");
  cmd->add_option("--baro-topic", opt->in.baro_topic,
                  "sensor_msgs/FluidPressure topic of a barometer; default: the bag's one such topic, if it has one");
  cmd->add_flag("--no-baro", opt->no_baro, "import no barometer");
  cmd->add_option("--calib", opt->calib, "Platform calibration YAML (l_b_r_*, q_b_r_* x y z w, radar_rate)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--imu-yaml", opt->imu_yaml,
                  "Kalibr imu.yaml: the IMU's noise densities for dataset.yaml (a bag carries none)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output dataset folder")->required();
  return [opt]() {
    // Read before the (long) import, so that a bad file is named at once.
    const std::optional<ImuNoise> noise =
        opt->imu_yaml.empty() ? std::nullopt : std::optional<ImuNoise>(read_kalibr_imu(opt->imu_yaml));
    if (!hw::rosbag_support()) throw Error("mrio was built without ROS bag support (run tools/install-deps)");
    if (!opt->calib.empty()) {
      opt->in.calib = hw::read_platform_calibration(opt->calib);
      if (opt->in.radar_topic.empty()) opt->in.radar_topic = opt->in.calib->radar_topic;
      if (opt->in.imu_topic.empty()) opt->in.imu_topic = opt->in.calib->imu_topic;
    }
    if (opt->in.radar_topic.empty()) throw Error("no radar topic: pass --radar-topic (or a --calib naming one)");
    if (opt->no_baro) {
      opt->in.baro_topic.clear();
    } else if (opt->in.baro_topic.empty()) {
      const std::vector<std::string> baro = hw::topics_of_type(opt->in.bag, "sensor_msgs/FluidPressure");
      if (baro.size() == 1) opt->in.baro_topic = baro.front();
      if (baro.size() > 1)
        std::fprintf(stderr, "%s: %zu sensor_msgs/FluidPressure topics (%s, ...): pass --baro-topic to import one\n",
                     opt->in.bag.c_str(), baro.size(), baro.front().c_str());
    }
    hw::RosbagImportReport rep;
    Dataset ds = hw::import_rosbag(opt->in, &rep);
    for (const auto& p : rep.problems) std::fprintf(stderr, "%s: %s\n", opt->in.bag.c_str(), p.c_str());
    ds.info.provenance["calibration"] = opt->calib.empty() ? "none (identity extrinsics)" : opt->calib;
    if (noise) {
      // The densities are the file's; the rate stays the one measured on the bag's stamps.
      const double measured = ds.info.imu.update_rate_hz;
      ds.info.imu = *noise;
      if (measured > 0.0) ds.info.imu.update_rate_hz = measured;
      if (measured > 0.0 && std::fabs(noise->update_rate_hz - measured) > 0.05 * measured)
        std::fprintf(stderr, "%s: update_rate %g Hz, but the bag's IMU runs at %.1f Hz (kept)\n", opt->imu_yaml.c_str(),
                     noise->update_rate_hz, measured);
      ds.info.provenance["imu_noise"] = opt->imu_yaml;
    }
    write_dataset(opt->out, ds);
    std::printf("%s: %zu scans (%zu empty), %zu points, %zu IMU samples, %zu barometer samples\n",
                opt->in.bag.c_str(), ds.radar.size(), rep.empty_scans, rep.points, ds.imu.size(), ds.baro.size());
    print_clock(rep.radar);
    print_clock(rep.imu);
    print_clock(rep.baro);
    if (!ds.imu.empty())
      std::printf("  radar scan to nearest IMU sample: median %.2f ms\n", 1e3 * rep.radar_to_nearest_imu_s);
    std::printf("wrote %s\n", opt->out.c_str());
    return 0;
  };
}

}  // namespace mrio::cli
