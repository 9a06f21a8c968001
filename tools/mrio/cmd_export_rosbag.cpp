// mrio export-rosbag: a dataset folder into a ROS1 bag (and its calibration file) for other estimators.
#include <cstdio>
#include <memory>

#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "hardware/rosbag_export.hpp"
#include "hardware/rosbag_import.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

Runner register_export_rosbag(CLI::App& app) {
  struct Options {
    std::string dataset, format = "ti_mmwave";
    hw::RosbagExportOptions out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "export-rosbag", "Write a dataset as a ROS1 bag (PointCloud2 radar, sensor_msgs/Imu and FluidPressure, ground-truth pose and twist)");
  cmd->add_option("DATASET", opt->dataset, "Dataset folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", opt->out.bag, "Bag file to write (its calibration goes beside it as NAME.calib.yaml)")
      ->required();
  cmd->add_option("--format", opt->format,
                  "Radar cloud layout: ti_mmwave (x, y, z, intensity, velocity; x forward) or rio (x, y, z, snr_db, "
                  "v_doppler_mps, noise_db, range; reve's axes, x right, y forward)")
      ->check(CLI::IsMember({"ti_mmwave", "rio"}))
      ->capture_default_str();
  cmd->add_option("--radar-topic", opt->out.radar_topic, "PointCloud2 topic")->capture_default_str();
  cmd->add_option("--imu-topic", opt->out.imu_topic, "sensor_msgs/Imu topic")->capture_default_str();
  cmd->add_option("--baro-topic", opt->out.baro_topic, "sensor_msgs/FluidPressure topic (when the dataset has baro.csv)")
      ->capture_default_str();
  cmd->add_option("--pose-topic", opt->out.pose_topic, "ground-truth geometry_msgs/PoseStamped topic (T_world_body)")
      ->capture_default_str();
  cmd->add_option("--twist-topic", opt->out.twist_topic,
                  "ground-truth geometry_msgs/TwistStamped topic (body-frame velocities)")
      ->capture_default_str();
  return [opt]() {
    if (!hw::rosbag_support()) throw Error("mrio was built without ROS bag support (run tools/install-deps)");
    opt->out.format = *hw::parse_bag_cloud_format(opt->format);
    const Dataset ds = read_dataset(opt->dataset);
    const hw::RosbagExportReport rep = hw::export_rosbag(ds, opt->out);
    std::printf("%s: %zu scans (%zu points) on %s as %s, %zu IMU samples on %s", opt->out.bag.c_str(), rep.scans,
                rep.points, opt->out.radar_topic.c_str(), opt->format.c_str(), rep.imu, opt->out.imu_topic.c_str());
    if (rep.baro > 0) std::printf(", %zu barometer samples on %s", rep.baro, opt->out.baro_topic.c_str());
    if (rep.poses > 0) {
      std::printf(", %zu ground-truth poses on %s and %s", rep.poses, opt->out.pose_topic.c_str(),
                  opt->out.twist_topic.c_str());
    }
    std::printf("\nwrote %s and %s\n", opt->out.bag.c_str(), rep.calibration.c_str());
    return 0;
  };
}

}  // namespace mrio::cli
