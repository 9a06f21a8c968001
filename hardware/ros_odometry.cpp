// The ROS node's estimator side: one clock per topic chosen on the stream's first messages, the messages put
// in time order until both clocks are chosen, then the same pipeline mrio run drives, fed as they come.
#include "hardware/ros_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <sstream>
#include <tuple>

#include "estimator/error.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/runner.hpp"
#include "estimator/time.hpp"
#include "estimator/trajectory.hpp"
#include "hardware/live.hpp"
#include "hardware/rosbag_import.hpp"

namespace mrio::hw {

namespace {

/// One topic's clock: undecided while its first messages arrive, then import-rosbag's rule (ClockRule).
struct StreamClock {
  std::string topic;
  bool decided = false;
  ClockRule rule;
  TimeNs last = std::numeric_limits<TimeNs>::min();
  std::size_t messages = 0, fed = 0, dropped = 0;

  template <class Msg>
  void decide(const std::vector<Msg>& waiting) {
    std::vector<std::pair<TimeNs, TimeNs>> receive_stamp;
    for (const auto& m : waiting) receive_stamp.emplace_back(m.bag_t, m.header_t);
    rule = choose_clock_rule(receive_stamp);
    decided = true;
  }
  /// The message's time, or nothing (with the reason) when it has none under the chosen rule.
  std::optional<TimeNs> time_of(TimeNs receive, TimeNs stamp, std::string& why) const {
    if (!rule.header_stamps && receive <= 0) {
      why = "it has neither a header stamp nor a receive time (the ROS clock had not started)";
      return std::nullopt;
    }
    if (rule.header_stamps && stamp <= 0) {
      why = "its header stamp is unset where the topic's first messages had stamps";
      return std::nullopt;
    }
    return rule.time(receive, stamp);
  }
  std::string describe() const {
    if (!decided) return topic + ": clock not chosen yet";
    if (!rule.header_stamps) return topic + ": receive time";
    if (rule.kept) return topic + ": header stamps as they are (on the receive clock already)";
    return topic + ": header stamps + " + format_seconds(rule.header_to_receive) + " s";
  }
};

/// True once the waiting messages with a receive time span the window.
template <class Msg>
bool window_full(const std::vector<Msg>& waiting, double window_s) {
  auto first = std::find_if(waiting.begin(), waiting.end(), [](const Msg& m) { return m.bag_t > 0; });
  return first != waiting.end() && ns_to_seconds(waiting.back().bag_t - first->bag_t) >= window_s;
}

double median_rate(const std::vector<TimeNs>& t) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < t.size(); ++i) dt.push_back(ns_to_seconds(t[i] - t[i - 1]));
  const double m = median_of(dt);
  return m > 0.0 ? 1.0 / m : 0.0;
}

}  // namespace

struct RosOdometry::Impl {
  RosOdometryOptions options;
  std::optional<PlatformCalibration> calib;
  PipelineConfig config;
  std::unique_ptr<OdometryPipeline> pipeline;
  std::unique_ptr<DatasetRecorder> recorder;
  StreamClock radar, imu;
  std::vector<rosbag_raw::Cloud> radar_waiting;
  std::vector<rosbag_raw::Imu> imu_waiting;
  std::deque<BodyImu> recent_imu;  // for the angular rate at a pose's time, in the body frame
  std::optional<std::uint64_t> last_frame;
  std::vector<std::string> problems;
  std::size_t non_finite_points = 0, poses = 0;
  bool warned_no_imu = false;

  bool started() const { return radar.decided && imu.decided; }

  std::string where(const StreamClock& c, std::size_t index, TimeNs receive) const {
    return c.topic + " message " + std::to_string(index) + " (received " + format_seconds(receive) + " s)";
  }
  void drop(StreamClock& c, std::size_t index, TimeNs receive, const std::string& why) {
    ++c.dropped;
    problems.push_back(where(c, index, receive) + ": " + why + ", dropped");
  }

  RosPose to_ros(const PoseEstimate& e) const {
    RosPose r;
    // The pose as mrio run writes it into estimate.tum: the same conversion, and the same second
    // normalisation a Trajectory applies, so the same numbers to the last bit.
    StampedPose sp = StampedPose::from_isometry(e.t, e.T_world_body);
    sp.q_world_body = normalised_quaternion(sp.q_world_body);
    const Eigen::Vector3d& p = sp.p_world;
    const Eigen::Quaterniond& q = sp.q_world_body;
    const Eigen::Matrix3d R = e.T_world_body.linear();
    r.t_ns = e.t;
    r.p = {p.x(), p.y(), p.z()};
    r.q = {q.x(), q.y(), q.z(), q.w()};
    // The filter's attitude error is a body-frame rotation; nav_msgs/Odometry's is about the header frame's axes.
    Matrix6d J = Matrix6d::Identity();
    J.bottomRightCorner<3, 3>() = R;
    const Matrix6d C = J * e.covariance * J.transpose();
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) r.pose_covariance[static_cast<std::size_t>(6 * i + j)] = C(i, j);
    const Eigen::Vector3d v = R.transpose() * e.v_world;
    r.v_body = {v.x(), v.y(), v.z()};
    // The rate of the newest IMU sample at or before the pose's time (the propagator's zero-order hold).
    const auto at = std::find_if(recent_imu.rbegin(), recent_imu.rend(), [&](const BodyImu& s) { return s.t <= e.t; });
    if (at != recent_imu.rend()) {
      const Eigen::Vector3d w = at->gyro - e.gyro_bias;
      r.omega_body = {w.x(), w.y(), w.z()};
    }
    r.matched = e.matched;
    return r;
  }

  std::vector<RosPose> convert(std::vector<PoseEstimate>&& out) {
    std::vector<RosPose> r;
    for (const auto& e : pipeline->take_revised()) {
      r.push_back(to_ros(e));
      r.back().revised = true;
    }
    for (const auto& e : out) r.push_back(to_ros(e));
    poses += out.size();
    return r;
  }

  /// True when the message goes on: it has a time, no problem, and comes after the topic's last; otherwise
  /// it is dropped and named.
  bool admit(StreamClock& c, std::size_t index, TimeNs receive, const std::optional<TimeNs>& t, std::string why) {
    if (why.empty() && t && *t <= c.last) why = "its time does not increase";
    if (!t || !why.empty()) {
      drop(c, index, receive, why);
      return false;
    }
    c.last = *t;
    ++c.fed;
    return true;
  }

  std::vector<RosPose> feed_cloud(const rosbag_raw::Cloud& c, std::size_t index) {
    std::string why;
    const std::optional<TimeNs> t = radar.time_of(c.bag_t, c.header_t, why);
    RadarScan s;
    if (t) why = decode_point_cloud(c, s, non_finite_points);
    if (!admit(radar, index, c.bag_t, t, why)) return {};
    s.t = *t;
    // Frame numbers must increase: the header's seq where it does, the next number otherwise (as imported).
    s.frame = last_frame && c.seq <= *last_frame ? *last_frame + 1 : c.seq;
    last_frame = s.frame;
    if (recorder) recorder->add_scan(s);
    return convert(pipeline->feed_radar(s));
  }

  std::vector<RosPose> feed_imu(const rosbag_raw::Imu& m, std::size_t index) {
    std::string why = m.error;
    std::optional<TimeNs> t;
    if (why.empty()) t = imu.time_of(m.bag_t, m.header_t, why);
    ImuSample s;
    s.accel = Eigen::Vector3d(m.accel[0], m.accel[1], m.accel[2]);
    s.gyro = Eigen::Vector3d(m.gyro[0], m.gyro[1], m.gyro[2]);
    if (t && why.empty() && (!s.accel.allFinite() || !s.gyro.allFinite()))
      why = "non-finite acceleration or angular velocity";
    if (!admit(imu, index, m.bag_t, t, why)) return {};
    s.t = *t;
    if (recorder) recorder->add_imu(s);
    pipeline->feed_imu(s);
    BodyImu b = s;
    b.gyro = config.rig.T_body_imu.linear() * s.gyro;
    recent_imu.push_back(b);
    if (recent_imu.size() > 1024) recent_imu.pop_front();
    return convert(pipeline->ready());
  }

  /// Both clocks chosen: the recording begins, and the waiting messages go in time order.
  std::vector<RosPose> start() {
    apply_same_clock_rule(radar.rule, imu.rule);
    // Each message's sort time (one without a time keeps its place: it is dropped with its reason when fed),
    // and the topics' rates for the recording.
    struct Item {
      TimeNs t;
      int kind;  // 0 IMU, 1 radar: an IMU sample first at equal times
      std::size_t index;
    };
    std::vector<Item> order;
    std::vector<TimeNs> times[2];
    auto add = [&](const auto& msgs, const StreamClock& c, int kind) {
      TimeNs prev = std::numeric_limits<TimeNs>::min();
      for (std::size_t i = 0; i < msgs.size(); ++i) {
        std::string why;
        if (const auto t = c.time_of(msgs[i].bag_t, msgs[i].header_t, why)) {
          prev = *t;
          times[kind].push_back(*t);
        }
        order.push_back({prev, kind, i});
      }
    };
    add(imu_waiting, imu, 0);
    add(radar_waiting, radar, 1);
    std::stable_sort(order.begin(), order.end(),
                     [](const Item& a, const Item& b) { return std::tie(a.t, a.kind) < std::tie(b.t, b.kind); });
    if (!options.record_dir.empty()) {
      DatasetInfo info = recording_info(calib, median_rate(times[1]), median_rate(times[0]));
      info.provenance = {{"tool", "mrio ROS node 0.1.0"},
                         {"radar_topic", options.radar_topic},
                         {"imu_topic", options.imu_topic},
                         {"time", radar.describe() + "; " + imu.describe()}};
      recorder = std::make_unique<DatasetRecorder>(options.record_dir, info);
    }
    std::vector<RosPose> out;
    for (const Item& it : order) {
      std::vector<RosPose> r = it.kind == 0 ? feed_imu(imu_waiting[it.index], it.index)
                                            : feed_cloud(radar_waiting[it.index], it.index);
      out.insert(out.end(), r.begin(), r.end());
    }
    radar_waiting.clear();
    imu_waiting.clear();
    return out;
  }

  std::vector<RosPose> maybe_start() {
    if (!radar.decided && window_full(radar_waiting, options.clock_window_s)) radar.decide(radar_waiting);
    if (!imu.decided && window_full(imu_waiting, options.clock_window_s)) imu.decide(imu_waiting);
    if (!imu.decided && imu_waiting.empty() && !warned_no_imu && radar_waiting.size() >= 100) {
      warned_no_imu = true;
      problems.push_back(imu.topic + ": no message after " + std::to_string(radar_waiting.size()) +
                         " radar scans; scans wait for the IMU");
    }
    return started() ? start() : std::vector<RosPose>{};
  }
};

std::array<std::string, 2> calibration_topics(const std::string& platform_calib_file) {
  const PlatformCalibration c = read_platform_calibration(platform_calib_file);
  return {c.radar_topic, c.imu_topic};
}

RosOdometry::RosOdometry(const RosOdometryOptions& o) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = o;
  if (!o.platform_calib_file.empty()) m.calib = read_platform_calibration(o.platform_calib_file);
  // mrio run's resolution on a dataset like the one import-rosbag makes of the same stream.
  Dataset like_imported;
  like_imported.info = recording_info(m.calib, 0.0, 0.0);
  m.config = variant_config(o.variant, run_base_config(like_imported, o.calibration_file, o.config_file));
  m.pipeline = std::make_unique<OdometryPipeline>(m.config);
  m.radar.topic = o.radar_topic.empty() ? "radar" : o.radar_topic;
  m.imu.topic = o.imu_topic.empty() ? "imu" : o.imu_topic;
  if (o.imu_topic.empty()) m.imu.decided = true;  // radar only
  if (!(o.clock_window_s >= 0.0)) throw Error("clock_window_s must be >= 0, not " + std::to_string(o.clock_window_s));
}

RosOdometry::~RosOdometry() = default;

std::vector<RosPose> RosOdometry::add_cloud(const rosbag_raw::Cloud& c) {
  Impl& m = *impl_;
  const std::size_t index = m.radar.messages++;
  if (m.started()) return m.feed_cloud(c, index);
  m.radar_waiting.push_back(c);
  return m.maybe_start();
}

std::vector<RosPose> RosOdometry::add_imu(const rosbag_raw::Imu& s) {
  Impl& m = *impl_;
  const std::size_t index = m.imu.messages++;
  if (m.started()) return m.feed_imu(s, index);
  m.imu_waiting.push_back(s);
  return m.maybe_start();
}

std::vector<RosPose> RosOdometry::finish() {
  Impl& m = *impl_;
  std::vector<RosPose> out;
  if (!m.started()) {
    // A stream shorter than the window: choose on what came.
    if (!m.radar.decided) m.radar.decide(m.radar_waiting);
    if (!m.imu.decided) m.imu.decide(m.imu_waiting);
    out = m.start();
  }
  std::vector<RosPose> rest = m.convert(m.pipeline->flush());
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

std::vector<float> RosOdometry::map_xyz() const {
  std::vector<float> out;
  for (const Eigen::Vector3d& p : impl_->pipeline->map_points())
    for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(p[k]));
  return out;
}

std::vector<std::string> RosOdometry::take_problems() {
  std::vector<std::string> out;
  out.swap(impl_->problems);
  return out;
}

std::string RosOdometry::config_yaml() const {
  return pipeline_config_yaml(impl_->config);
}

std::string RosOdometry::summary() const {
  const Impl& m = *impl_;
  std::ostringstream s;
  s << m.radar.messages << " radar messages (" << m.radar.fed << " fed, " << m.radar.dropped << " dropped), "
    << m.imu.messages << " IMU messages (" << m.imu.fed << " fed, " << m.imu.dropped << " dropped), " << m.poses
    << " poses, " << m.non_finite_points << " non-finite points dropped; " << m.radar.describe() << "; "
    << m.imu.describe();
  return s.str();
}

}  // namespace mrio::hw
