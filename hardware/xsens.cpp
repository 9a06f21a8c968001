#include "hardware/xsens.hpp"

#include <chrono>
#include <cstring>

#include "estimator/error.hpp"
#include "hardware/serial_port.hpp"

namespace mrio::hw {

namespace {

constexpr std::uint8_t kPreamble = 0xFA, kBusId = 0xFF, kMtData2 = 0x36;

float be_f32(const std::uint8_t* p) {
  const std::uint32_t v = static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
                          static_cast<std::uint32_t>(p[2]) << 8 | p[3];
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}
void put_be_f32(std::vector<std::uint8_t>& b, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(v >> s));
}

}  // namespace

void XsensParser::feed(const std::uint8_t* data, std::size_t n) {
  buf_.insert(buf_.end(), data, data + n);
}

std::optional<XsensSample> XsensParser::next() {
  std::size_t i = 0;
  auto consume = [&](std::size_t k) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(k));
    offset_ += k;
  };
  while (true) {
    while (i < buf_.size() && !(buf_[i] == kPreamble && (i + 1 >= buf_.size() || buf_[i + 1] == kBusId))) ++i;
    if (i > 0) {
      stats_.skipped_bytes += i;
      consume(i);
      i = 0;
    }
    if (buf_.size() < 5) return std::nullopt;
    std::size_t len = buf_[3], head = 4;
    if (len == 0xFF) {
      if (buf_.size() < 6) return std::nullopt;
      len = static_cast<std::size_t>(buf_[4]) << 8 | buf_[5];
      head = 6;
    }
    const std::size_t total = head + len + 1;
    if (buf_.size() < total) return std::nullopt;
    unsigned sum = 0;
    for (std::size_t k = 1; k < total; ++k) sum += buf_[k];
    if ((sum & 0xFF) != 0) {
      ++stats_.bad_checksums;
      stats_.skipped_bytes += 1;
      consume(1);  // resync after this preamble
      continue;
    }
    XsensSample s;
    s.byte_offset = offset_;
    const std::uint8_t mid = buf_[2];
    bool ok = mid == kMtData2;
    for (std::size_t p = head; ok && p + 3 <= head + len;) {
      const std::uint16_t id = static_cast<std::uint16_t>(buf_[p] << 8 | buf_[p + 1]);
      const std::size_t size = buf_[p + 2];
      const std::uint8_t* d = buf_.data() + p + 3;
      if (p + 3 + size > head + len) {
        ok = false;
        break;
      }
      if (id == 0x1020 && size == 2) s.packet_counter = static_cast<std::uint16_t>(d[0] << 8 | d[1]);
      if (id == 0x1060 && size == 4)
        s.sample_time_fine = static_cast<std::uint32_t>(d[0]) << 24 | static_cast<std::uint32_t>(d[1]) << 16 |
                             static_cast<std::uint32_t>(d[2]) << 8 | d[3];
      if ((id & 0xFFF0) == 0x4020 && size == 12)
        s.acceleration = Eigen::Vector3d(be_f32(d), be_f32(d + 4), be_f32(d + 8));
      if ((id & 0xFFF0) == 0x8020 && size == 12)
        s.rate_of_turn = Eigen::Vector3d(be_f32(d), be_f32(d + 4), be_f32(d + 8));
      if (id == 0x3010 && size == 4)
        s.baro_pressure_pa = static_cast<std::uint32_t>(d[0]) << 24 | static_cast<std::uint32_t>(d[1]) << 16 |
                             static_cast<std::uint32_t>(d[2]) << 8 | d[3];
      p += 3 + size;
    }
    if (mid != kMtData2 && control_.size() < 64) {  // bounded: a reader that never asks loses old ones only
      control_.push_back({mid, std::vector<std::uint8_t>(buf_.begin() + static_cast<std::ptrdiff_t>(head),
                                                         buf_.begin() + static_cast<std::ptrdiff_t>(head + len))});
    }
    consume(total);
    if (!ok) {
      ++stats_.other_messages;
      continue;
    }
    ++stats_.messages;
    if (s.packet_counter && last_counter_) {
      const std::uint16_t expect = static_cast<std::uint16_t>(*last_counter_ + 1);
      if (*s.packet_counter != expect) stats_.counter_gaps += static_cast<std::uint16_t>(*s.packet_counter - expect);
    }
    if (s.packet_counter) last_counter_ = s.packet_counter;
    return s;
  }
}

std::vector<std::uint8_t> encode_mtdata2(const XsensSample& s) {
  std::vector<std::uint8_t> payload;
  auto packet = [&](std::uint16_t id, const std::vector<std::uint8_t>& data) {
    payload.push_back(static_cast<std::uint8_t>(id >> 8));
    payload.push_back(static_cast<std::uint8_t>(id));
    payload.push_back(static_cast<std::uint8_t>(data.size()));
    payload.insert(payload.end(), data.begin(), data.end());
  };
  if (s.packet_counter)
    packet(0x1020, {static_cast<std::uint8_t>(*s.packet_counter >> 8), static_cast<std::uint8_t>(*s.packet_counter)});
  const auto be32 = [](std::uint32_t v) {
    return std::vector<std::uint8_t>{static_cast<std::uint8_t>(v >> 24), static_cast<std::uint8_t>(v >> 16),
                                     static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)};
  };
  if (s.sample_time_fine) packet(0x1060, be32(*s.sample_time_fine));
  if (s.baro_pressure_pa) packet(0x3010, be32(*s.baro_pressure_pa));
  for (const auto& [id, vec] :
       {std::pair{std::uint16_t{0x4020}, s.acceleration}, std::pair{std::uint16_t{0x8020}, s.rate_of_turn}}) {
    if (!vec) continue;
    std::vector<std::uint8_t> d;
    for (int k = 0; k < 3; ++k) put_be_f32(d, static_cast<float>((*vec)[k]));
    packet(id, d);
  }
  return encode_xbus(kMtData2, payload);
}

std::optional<XbusMessage> XsensParser::next_control() {
  if (control_.empty()) return std::nullopt;
  XbusMessage m = std::move(control_.front());
  control_.erase(control_.begin());
  return m;
}

std::vector<std::uint8_t> encode_xbus(std::uint8_t mid, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out = {kPreamble, kBusId, mid};
  if (payload.size() < 0xFF) {
    out.push_back(static_cast<std::uint8_t>(payload.size()));
  } else {
    out.push_back(0xFF);
    out.push_back(static_cast<std::uint8_t>(payload.size() >> 8));
    out.push_back(static_cast<std::uint8_t>(payload.size()));
  }
  out.insert(out.end(), payload.begin(), payload.end());
  unsigned sum = 0;
  for (std::size_t k = 1; k < out.size(); ++k) sum += out[k];
  out.push_back(static_cast<std::uint8_t>((256 - (sum & 0xFF)) & 0xFF));
  return out;
}

std::vector<std::uint8_t> encode_output_configuration(const std::vector<XsensOutput>& outputs) {
  std::vector<std::uint8_t> out;
  for (const auto& o : outputs) {
    for (std::uint16_t v : {o.data_id, o.rate_hz}) {
      out.push_back(static_cast<std::uint8_t>(v >> 8));
      out.push_back(static_cast<std::uint8_t>(v));
    }
  }
  return out;
}

std::optional<std::vector<XsensOutput>> decode_output_configuration(const std::vector<std::uint8_t>& d) {
  if (d.size() % 4 != 0) return std::nullopt;
  std::vector<XsensOutput> out;
  for (std::size_t i = 0; i < d.size(); i += 4) {
    out.push_back(
        {static_cast<std::uint16_t>(d[i] << 8 | d[i + 1]), static_cast<std::uint16_t>(d[i + 2] << 8 | d[i + 3])});
  }
  return out;
}

std::vector<XsensOutput> milli_rio_outputs(std::uint16_t rate_hz, std::uint16_t baro_rate_hz) {
  // Counter and sample time go with every message (0xFFFF: "with each packet").
  std::vector<XsensOutput> out = {{0x1020, 0xFFFF}, {0x1060, 0xFFFF}, {0x4020, rate_hz}, {0x8020, rate_hz}};
  if (baro_rate_hz > 0) out.push_back({0x3010, baro_rate_hz});
  return out;
}

void configure_xsens(SerialPort& port, std::uint16_t rate_hz, int timeout_ms, std::uint16_t baro_rate_hz) {
  XsensParser parser;
  auto command = [&](const char* step, std::uint8_t mid, const std::vector<std::uint8_t>& data) {
    const auto bytes = encode_xbus(mid, data);
    port.write_all(bytes.data(), bytes.size());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    std::uint8_t buf[512];
    while (std::chrono::steady_clock::now() < deadline) {
      const std::size_t n = port.read_some(buf, sizeof buf, 20);
      parser.feed(buf, n);
      while (parser.next()) {
      }  // measurement data still streaming
      while (auto m = parser.next_control()) {
        if (m->mid == xbus::kError) {
          const int code = m->data.empty() ? -1 : m->data[0];
          throw Error(port.name() + ": Xsens " + step + ": the device answered error " + std::to_string(code));
        }
        if (m->mid == mid + 1) return m->data;
      }
    }
    throw Error(port.name() + ": Xsens " + step + ": no acknowledgement within " + std::to_string(timeout_ms) + " ms");
  };
  command("GoToConfig", xbus::kGoToConfig, {});
  const auto wanted = milli_rio_outputs(rate_hz, baro_rate_hz);
  const auto ack =
      command("SetOutputConfiguration", xbus::kSetOutputConfiguration, encode_output_configuration(wanted));
  const auto got = decode_output_configuration(ack);
  if (!got || *got != wanted)
    throw Error(port.name() + ": Xsens SetOutputConfiguration: the device acknowledged a different configuration");
  command("GoToMeasurement", xbus::kGoToMeasurement, {});
}

std::optional<ImuSample> to_imu_sample(const XsensSample& s, TimeNs t) {
  if (!s.acceleration || !s.rate_of_turn) return std::nullopt;
  ImuSample m;
  m.t = t;
  m.accel = *s.acceleration;
  m.gyro = *s.rate_of_turn;
  return m;
}

}  // namespace mrio::hw
