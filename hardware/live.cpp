#include "hardware/live.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"
#include "hardware/awr_cli.hpp"
#include "hardware/xsens.hpp"

namespace mrio::hw {

namespace {

std::FILE* open_append(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (!f) throw Error(path + ": cannot open for appending");
  return f;
}

void write_row(std::FILE* f, const std::string& row, const std::string& what) {
  if (std::fwrite(row.data(), 1, row.size(), f) != row.size() || std::fflush(f) != 0)
    throw Error(what + ": write failed");
}

TimeNs host_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

DatasetRecorder::DatasetRecorder(const std::string& dir, const DatasetInfo& info) : dir_(dir) {
  Dataset empty;
  empty.info = info;
  write_dataset(dir, empty);  // dataset.yaml and the CSV headers
  imu_ = open_append(dir + "/imu.csv");
  frames_ = open_append(dir + "/radar_frames.csv");
  radar_ = open_append(dir + "/radar.csv");
}

DatasetRecorder::~DatasetRecorder() {
  for (std::FILE* f : {imu_, frames_, radar_, baro_}) {
    if (f) std::fclose(f);
  }
}

void DatasetRecorder::add_imu(const ImuSample& s) {
  if (s.t <= last_imu_ || !s.gyro.allFinite() || !s.accel.allFinite()) return;  // never write what the reader rejects
  std::string row;
  append_imu_row(row, s);
  write_row(imu_, row, dir_ + "/imu.csv");
  last_imu_ = s.t;
}

void DatasetRecorder::add_baro(const BaroSample& s) {
  if (s.t <= last_baro_ || !s.valid()) return;
  std::string row;
  if (!baro_) {
    baro_ = open_append(dir_ + "/baro.csv");
    row = std::string(kBaroCsvHeader) + "\n";
  }
  append_baro_row(row, s);
  write_row(baro_, row, dir_ + "/baro.csv");
  last_baro_ = s.t;
}

void DatasetRecorder::add_scan(const RadarScan& s) {
  if (s.t <= last_scan_ || (any_frame_ && s.frame <= last_frame_)) return;
  RadarScan clean;
  clean.t = s.t;
  clean.frame = s.frame;
  for (const auto& d : s.detections) {
    if (d.p_radar.allFinite()) clean.detections.push_back(d);
  }
  // Detections first, then the frame row that vouches for them.
  std::string rows;
  append_detection_rows(rows, clean, false);
  write_row(radar_, rows, dir_ + "/radar.csv");
  std::string f;
  append_frame_row(f, clean);
  write_row(frames_, f, dir_ + "/radar_frames.csv");
  last_scan_ = s.t;
  last_frame_ = s.frame;
  any_frame_ = true;
}

DeviceEmulator::DeviceEmulator(Dataset dataset, double speed)
    : ds_(std::move(dataset)),
      speed_(speed),
      data_(open_pty("AWR1843 data emulator")),
      imu_(open_pty("Xsens emulator")) {
  thread_ = std::thread([this] { stream(); });
}

DeviceEmulator::~DeviceEmulator() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

std::vector<XsensOutput> DeviceEmulator::imu_outputs() const {
  std::lock_guard<std::mutex> lock(imu_mutex_);
  return imu_outputs_;
}

bool DeviceEmulator::wants_baro() const {
  std::lock_guard<std::mutex> lock(imu_mutex_);
  return imu_outputs_.empty() ||
         std::any_of(imu_outputs_.begin(), imu_outputs_.end(), [](const XsensOutput& o) { return o.data_id == 0x3010; });
}

bool DeviceEmulator::serve_imu() {
  std::uint8_t buf[256];
  const std::size_t n = imu_.master.read_some(buf, sizeof buf, 0);
  if (n == 0) return imu_measuring_;
  imu_commands_.feed(buf, n);
  while (imu_commands_.next()) {
  }
  while (auto m = imu_commands_.next_control()) {
    std::vector<std::uint8_t> reply;
    switch (m->mid) {
      case xbus::kGoToConfig:
        imu_measuring_ = false;
        reply = encode_xbus(xbus::kGoToConfig + 1, {});
        break;
      case xbus::kGoToMeasurement:
        imu_measuring_ = true;
        reply = encode_xbus(xbus::kGoToMeasurement + 1, {});
        break;
      case xbus::kSetOutputConfiguration: {
        // This emulator serves the dataset's samples as they are: it accepts the outputs it can fill, at
        // the dataset's rate, and answers "invalid parameter" (33) to anything else, as an MTi would.
        const auto outs = decode_output_configuration(m->data);
        const auto rate = static_cast<std::uint16_t>(std::lround(ds_.info.imu.update_rate_hz));
        bool ok = outs && !imu_measuring_;
        for (const auto& o : outs.value_or(std::vector<XsensOutput>{})) {
          const bool known = o.data_id == 0x1020 || o.data_id == 0x1060 || (o.data_id & 0xFFF0) == 0x4020 ||
                             (o.data_id & 0xFFF0) == 0x8020;
          // The barometer only where the dataset has one, at most 50 Hz as on an MTi.
          const bool baro = o.data_id == 0x3010 && !ds_.baro.empty() && o.rate_hz > 0 && o.rate_hz <= 50;
          ok = ok && (baro || (known && (o.rate_hz == 0xFFFF || o.rate_hz == rate)));
        }
        if (ok) {
          std::lock_guard<std::mutex> lock(imu_mutex_);
          imu_outputs_ = *outs;
          reply = encode_xbus(xbus::kSetOutputConfiguration + 1, m->data);
        } else {
          reply = encode_xbus(xbus::kError, {33});
        }
        break;
      }
      default: reply = encode_xbus(xbus::kError, {4});  // invalid message
    }
    imu_.master.write_all(reply.data(), reply.size(), &running_);
  }
  return imu_measuring_;
}

void DeviceEmulator::stream() {
  try {
    while (running_ && !cli_.sensor_started()) {
      serve_imu();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  } catch (const SerialError&) {
    finished_ = true;
    return;
  }
  if (!running_) return;
  const auto t0 = std::chrono::steady_clock::now();
  TimeNs first = std::numeric_limits<TimeNs>::max();
  if (!ds_.radar.empty()) first = std::min(first, ds_.radar.front().t);
  if (!ds_.imu.empty()) first = std::min(first, ds_.imu.front().t);
  std::size_t i = 0, k = 0, b = 0;
  std::uint16_t counter = 0;
  try {
    while (running_ && (i < ds_.imu.size() || k < ds_.radar.size())) {
      const bool imu_next = k >= ds_.radar.size() || (i < ds_.imu.size() && ds_.imu[i].t <= ds_.radar[k].t);
      const TimeNs t = imu_next ? ds_.imu[i].t : ds_.radar[k].t;
      std::this_thread::sleep_until(
          t0 + std::chrono::nanoseconds(static_cast<TimeNs>(static_cast<double>(t - first) / speed_)));
      if (imu_next && !serve_imu()) {
        ++i;  // in config mode an MTi does not measure
      } else if (imu_next) {
        XsensSample s;
        s.packet_counter = counter++;
        s.sample_time_fine = static_cast<std::uint32_t>((ds_.imu[i].t - first) / 100000);
        s.acceleration = ds_.imu[i].accel;
        s.rate_of_turn = ds_.imu[i].gyro;
        // The newest barometer sample not sent yet goes with this message, if the client wants it (it asked
        // for 0x3010, or never configured the outputs).
        bool sent_baro = false;
        while (b < ds_.baro.size() && ds_.baro[b].t <= ds_.imu[i].t) {
          if (!sent_baro && wants_baro()) {
            s.baro_pressure_pa = static_cast<std::uint32_t>(std::lround(ds_.baro[b].pressure_pa));
            sent_baro = true;
          }
          ++b;
        }
        const auto bytes = encode_mtdata2(s);
        if (!imu_.master.write_all(bytes.data(), bytes.size(), &running_)) break;
        ++i;
      } else {
        const auto bytes = encode_tlv_frame(from_radar_scan(ds_.radar[k]));
        if (!data_.master.write_all(bytes.data(), bytes.size(), &running_)) break;
        ++k;
      }
    }
  } catch (const SerialError&) {
    // the client unplugged
  }
  finished_ = true;
}

LiveResult run_live(const LiveConfig& c, const RadarConfig& cfg, const std::atomic<bool>& stop,
                    const std::function<void(const RadarScan&)>& on_scan,
                    const std::function<void(const ImuSample&)>& on_imu,
                    const std::function<void(const BaroSample&)>& on_baro) {
  LiveResult out;
  // Data ports first, so nothing the radar sends after sensorStart is missed.
  SerialPort data(c.data_port, c.data_baud);
  std::optional<SerialPort> imu;
  if (!c.imu_port.empty()) imu.emplace(c.imu_port, c.imu_baud);
  if (imu && c.imu_rate_hz > 0) configure_xsens(*imu, c.imu_rate_hz, 1000, c.imu_baro_rate_hz);
  SerialPort cli(c.cli_port, c.cli_baud);
  upload_config(cli, cfg);
  DatasetInfo info;
  info.source = "live";
  info.radar = summarize(cfg);
  info.imu = {0.0, 0.0, 0.0, 0.0, 0.0};
  info.provenance = {{"tool", "mrio live 0.1.0"},
                     {"cli_port", c.cli_port},
                     {"data_port", c.data_port},
                     {"imu_port", c.imu_port},
                     {"time", "host clock at reception"}};
  DatasetRecorder rec(c.out_dir, info);
  TlvStreamParser tlv;
  XsensParser xs;
  const auto start = std::chrono::steady_clock::now();
  auto last_data = start;
  std::uint8_t buf[4096];
  std::vector<TimeNs> scan_times, imu_times;
  std::vector<double> host_minus_sensor;
  std::optional<TimeNs> imu_offset;  // host - sensor clock, the least-delayed arrival so far
  while (true) {
    if (stop) {
      out.stop_reason = "stopped";
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (c.duration_s > 0 && now - start > std::chrono::duration<double>(c.duration_s)) {
      out.stop_reason = "duration reached";
      break;
    }
    if (c.duration_s <= 0 && now - last_data > std::chrono::duration<double>(c.idle_timeout_s)) {
      out.stop_reason = "device quiet";
      break;
    }
    std::size_t n = data.read_some(buf, sizeof buf, 2);
    if (n > 0) {
      last_data = std::chrono::steady_clock::now();
      tlv.feed(buf, n);
      while (auto f = tlv.next()) {
        // Radar time is the reference: the frame takes the host time of its arrival.
        const RadarScan scan = to_radar_scan(*f, host_now());
        rec.add_scan(scan);
        scan_times.push_back(scan.t);
        ++out.scans;
        if (on_scan) on_scan(scan);
      }
    }
    if (imu) {
      n = imu->read_some(buf, sizeof buf, 2);
      if (n > 0) {
        last_data = std::chrono::steady_clock::now();
        xs.feed(buf, n);
        while (auto s = xs.next()) {
          // IMU samples keep the sensor's own spacing (SampleTimeFine), put on the host clock by the smallest
          // arrival delay seen so far: USB/serial arrival jitter stays out of the estimator's timing.
          const TimeNs arrival = host_now();
          TimeNs stamp = arrival;
          if (s->sample_time_fine) {
            const TimeNs sensor = static_cast<TimeNs>(*s->sample_time_fine) * 100000;
            const TimeNs delay = arrival - sensor;
            host_minus_sensor.push_back(ns_to_seconds(delay));
            if (c.imu_sensor_clock) {
              if (!imu_offset || delay < *imu_offset) imu_offset = delay;
              stamp = sensor + *imu_offset;
            }
          }
          if (auto m = to_imu_sample(*s, stamp)) {
            rec.add_imu(*m);
            if (imu_times.empty() || m->t > imu_times.back()) imu_times.push_back(m->t);
            ++out.imu_samples;
            if (on_imu) on_imu(*m);
          }
          if (s->baro_pressure_pa && *s->baro_pressure_pa > 0) {  // the sample's own time, as the IMU's
            const BaroSample p{stamp, static_cast<double>(*s->baro_pressure_pa)};
            rec.add_baro(p);
            ++out.baro_samples;
            if (on_baro) on_baro(p);
          }
        }
      }
    }
  }
  out.radar = tlv.stats();
  const std::vector<double> gaps = nearest_time_gaps(scan_times, imu_times);
  out.radar_to_nearest_imu_median_s = median_of(gaps);
  for (double g : gaps) out.radar_to_nearest_imu_max_s = std::max(out.radar_to_nearest_imu_max_s, g);
  if (!host_minus_sensor.empty()) {
    out.imu_host_minus_sensor_s = median_of(host_minus_sensor);
    double s2 = 0.0;
    for (double d : host_minus_sensor) s2 += (d - out.imu_host_minus_sensor_s) * (d - out.imu_host_minus_sensor_s);
    out.imu_arrival_jitter_s = std::sqrt(s2 / static_cast<double>(host_minus_sensor.size()));
    std::vector<double> deviation;
    deviation.reserve(host_minus_sensor.size());
    for (double d : host_minus_sensor) deviation.push_back(std::abs(d - out.imu_host_minus_sensor_s));
    out.imu_arrival_jitter_robust_s = 1.4826 * median_of(deviation);
  }
  try {
    send_command(cli, "sensorStop", 500);
  } catch (const Error&) {
    // the device may be gone already
  }
  return out;
}

}  // namespace mrio::hw
