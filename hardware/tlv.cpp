#include "hardware/tlv.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "estimator/error.hpp"

namespace mrio::hw {

namespace {

constexpr std::uint8_t kMagic[8] = {0x02, 0x01, 0x04, 0x03, 0x06, 0x05, 0x08, 0x07};
constexpr std::size_t kHeaderBytes = 40;
constexpr std::uint32_t kMaxTlvs = 32;
constexpr float kMaxCoordinate = 200.0f;  // m: beyond any AWR range; a larger value is a damaged float

std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
std::uint16_t u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | p[1] << 8);
}
float f32(const std::uint8_t* p) {
  const std::uint32_t v = u32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}
void put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v));
  b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void putf(std::vector<std::uint8_t>& b, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  put32(b, v);
}

const std::uint8_t* find_magic(const std::uint8_t* begin, const std::uint8_t* end) {
  const std::uint8_t* it = std::search(begin, end, std::begin(kMagic), std::end(kMagic));
  return it == end ? nullptr : it;
}

}  // namespace

void TlvStreamParser::feed(const std::uint8_t* data, std::size_t n) {
  // Compact now and then so the buffer does not grow with the stream.
  if (start_ > 65536 && start_ > buf_.size() / 2) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buf_.insert(buf_.end(), data, data + n);
  stats_.bytes += n;
}

void TlvStreamParser::drop(std::size_t n) {
  start_ += n;
  offset_ += n;
}

bool TlvStreamParser::validate(const std::uint8_t* p, std::size_t avail, TlvFrame& f, std::string& why,
                               bool& need_more) const {
  need_more = false;
  if (avail < kHeaderBytes) {
    need_more = true;
    return false;
  }
  TlvFrameHeader& h = f.header;
  h.version = u32(p + 8);
  h.total_packet_len = u32(p + 12);
  h.platform = u32(p + 16);
  h.frame_number = u32(p + 20);
  h.time_cpu_cycles = u32(p + 24);
  h.num_detected_obj = u32(p + 28);
  h.num_tlvs = u32(p + 32);
  h.sub_frame_number = u32(p + 36);
  if (h.total_packet_len < kHeaderBytes || h.total_packet_len > kMaxFrameBytes || h.total_packet_len % 32 != 0) {
    why = "totalPacketLen " + std::to_string(h.total_packet_len) + " is not a multiple of 32 in [40, 1 MiB]";
    return false;
  }
  if (h.num_tlvs > kMaxTlvs) {
    why = "numTLVs " + std::to_string(h.num_tlvs) + " exceeds " + std::to_string(kMaxTlvs);
    return false;
  }
  if (h.num_detected_obj > 65535) {
    why = "numDetectedObj " + std::to_string(h.num_detected_obj) + " is implausible";
    return false;
  }
  // A new magic word before this frame's declared end means it was cut off (no point in waiting for it).
  const std::size_t span = std::min<std::size_t>(avail, h.total_packet_len);
  if (find_magic(p + 8, p + span)) {
    why = "cut off: the next frame starts inside its declared length";
    return false;
  }
  if (avail < h.total_packet_len) {
    need_more = true;
    return false;
  }
  const std::uint8_t* end = p + h.total_packet_len;
  const std::uint8_t* q = p + kHeaderBytes;
  bool have_points = false;
  for (std::uint32_t t = 0; t < h.num_tlvs; ++t) {
    if (end - q < 8) {
      why = "TLV " + std::to_string(t) + " header runs past the frame";
      return false;
    }
    const std::uint32_t type = u32(q), len = u32(q + 4);
    q += 8;
    if (len > static_cast<std::uint32_t>(end - q)) {
      why = "TLV " + std::to_string(t) + " (type " + std::to_string(type) + ") length " + std::to_string(len) +
            " runs past the frame";
      return false;
    }
    switch (type) {
      case 1: {
        if (len != 16u * h.num_detected_obj) {
          why = "points TLV holds " + std::to_string(len) + " bytes for " + std::to_string(h.num_detected_obj) +
                " points";
          return false;
        }
        f.points.resize(h.num_detected_obj);
        for (std::uint32_t i = 0; i < h.num_detected_obj; ++i) {
          TiPoint& pt = f.points[i];
          pt.x = f32(q + 16 * i);
          pt.y = f32(q + 16 * i + 4);
          pt.z = f32(q + 16 * i + 8);
          pt.velocity = f32(q + 16 * i + 12);
          for (float v : {pt.x, pt.y, pt.z, pt.velocity}) {
            if (!std::isfinite(v) || std::fabs(v) > kMaxCoordinate) {
              why = "point " + std::to_string(i) + " has a damaged value";
              return false;
            }
          }
        }
        have_points = true;
        break;
      }
      case 7: {
        if (len != 4u * h.num_detected_obj) {
          why = "side-info TLV holds " + std::to_string(len) + " bytes for " + std::to_string(h.num_detected_obj) +
                " points";
          return false;
        }
        f.side_info.resize(h.num_detected_obj);
        for (std::uint32_t i = 0; i < h.num_detected_obj; ++i) {
          f.side_info[i].snr = static_cast<std::int16_t>(u16(q + 4 * i));
          f.side_info[i].noise = static_cast<std::int16_t>(u16(q + 4 * i + 2));
        }
        break;
      }
      case 2:
      case 3: {
        if (len % 2 != 0) {
          why = "profile TLV length " + std::to_string(len) + " is odd";
          return false;
        }
        auto& prof = type == 2 ? f.range_profile : f.noise_profile;
        prof.resize(len / 2);
        for (std::uint32_t i = 0; i < len / 2; ++i) prof[i] = u16(q + 2 * i);
        break;
      }
      case 6: {
        if (len != 24) {
          why = "stats TLV length " + std::to_string(len) + " is not 24";
          return false;
        }
        std::array<std::uint32_t, 6> s{};
        for (int i = 0; i < 6; ++i) s[static_cast<std::size_t>(i)] = u32(q + 4 * i);
        f.stats = s;
        break;
      }
      default:
        if (type == 0 || type > 1000) {
          why = "TLV " + std::to_string(t) + " has unknown type " + std::to_string(type);
          return false;
        }
        f.skipped_types.push_back(type);
    }
    q += len;
  }
  if (!have_points && h.num_detected_obj != 0) {
    why = "numDetectedObj " + std::to_string(h.num_detected_obj) + " but no points TLV";
    return false;
  }
  return true;
}

std::optional<TlvFrame> TlvStreamParser::next() {
  while (true) {
    const std::uint8_t* begin = buf_.data() + start_;
    const std::uint8_t* end = buf_.data() + buf_.size();
    const std::uint8_t* m = find_magic(begin, end);
    if (!m) {
      // Keep the last 7 bytes: they may be the start of a magic word split across feeds.
      const std::size_t keep = std::min<std::size_t>(7, static_cast<std::size_t>(end - begin));
      const std::size_t skip = static_cast<std::size_t>(end - begin) - keep;
      stats_.skipped_bytes += skip;
      drop(skip);
      return std::nullopt;
    }
    if (m > begin) {
      const std::size_t skip = static_cast<std::size_t>(m - begin);
      stats_.skipped_bytes += skip;
      errors_.push_back("byte " + std::to_string(offset_) + ": skipped " + std::to_string(skip) +
                        " bytes before a magic word");
      drop(skip);
      continue;
    }
    TlvFrame f;
    f.byte_offset = offset_;
    std::string why;
    bool need_more = false;
    if (validate(m, static_cast<std::size_t>(end - m), f, why, need_more)) {
      drop(f.header.total_packet_len);
      ++stats_.frames;
      if (last_frame_ && f.header.frame_number > *last_frame_ + 1)
        stats_.frame_gaps += f.header.frame_number - *last_frame_ - 1;
      last_frame_ = f.header.frame_number;
      return f;
    }
    if (need_more) return std::nullopt;
    ++stats_.bad_frames;
    errors_.push_back("byte " + std::to_string(offset_) + ": frame " + std::to_string(f.header.frame_number) +
                      " dropped: " + why);
    // Resync: hunt for the next magic word after this one.
    stats_.skipped_bytes += 8;
    drop(8);
  }
}

void TlvStreamParser::finish() {
  const std::size_t left = buf_.size() - start_;
  if (left > 0) {
    const std::uint8_t* begin = buf_.data() + start_;
    if (find_magic(begin, begin + left)) {
      ++stats_.bad_frames;
      errors_.push_back("byte " + std::to_string(offset_) + ": incomplete frame at end of stream (" +
                        std::to_string(left) + " bytes)");
    }
    stats_.skipped_bytes += left;
    drop(left);
  }
}

std::vector<TlvFrame> parse_tlv_stream(const std::vector<std::uint8_t>& bytes, TlvParserStats* stats,
                                       std::vector<std::string>* errors) {
  TlvStreamParser p;
  p.feed(bytes);
  std::vector<TlvFrame> out;
  while (auto f = p.next()) out.push_back(std::move(*f));
  p.finish();
  if (stats) *stats = p.stats();
  if (errors) *errors = p.errors();
  return out;
}

std::vector<std::uint8_t> encode_tlv_frame(const TlvFrame& f) {
  std::vector<std::uint8_t> body;
  std::uint32_t tlvs = 0;
  auto tlv = [&](std::uint32_t type, const std::vector<std::uint8_t>& payload) {
    put32(body, type);
    put32(body, static_cast<std::uint32_t>(payload.size()));
    body.insert(body.end(), payload.begin(), payload.end());
    ++tlvs;
  };
  std::vector<std::uint8_t> pl;
  for (const auto& p : f.points) {
    putf(pl, p.x);
    putf(pl, p.y);
    putf(pl, p.z);
    putf(pl, p.velocity);
  }
  tlv(1, pl);  // real streams send an empty type-1 TLV when nothing was detected
  if (!f.side_info.empty()) {
    pl.clear();
    for (const auto& s : f.side_info) {
      put16(pl, static_cast<std::uint16_t>(s.snr));
      put16(pl, static_cast<std::uint16_t>(s.noise));
    }
    tlv(7, pl);
  }
  for (std::uint32_t type : {2u, 3u}) {
    const auto& prof = type == 2 ? f.range_profile : f.noise_profile;
    if (prof.empty()) continue;
    pl.clear();
    for (auto v : prof) put16(pl, v);
    tlv(type, pl);
  }
  if (f.stats) {
    pl.clear();
    for (auto v : *f.stats) put32(pl, v);
    tlv(6, pl);
  }
  std::vector<std::uint8_t> out(std::begin(kMagic), std::end(kMagic));
  const std::size_t raw = kHeaderBytes + body.size();
  const std::uint32_t total = static_cast<std::uint32_t>((raw + 31) / 32 * 32);
  put32(out, f.header.version);
  put32(out, total);
  put32(out, f.header.platform);
  put32(out, f.header.frame_number);
  put32(out, f.header.time_cpu_cycles);
  put32(out, static_cast<std::uint32_t>(f.points.size()));
  put32(out, tlvs);
  put32(out, f.header.sub_frame_number);
  out.insert(out.end(), body.begin(), body.end());
  out.resize(total, 0x0F);  // padding; never contains the magic word
  return out;
}

RadarScan to_radar_scan(const TlvFrame& f, TimeNs host_time) {
  RadarScan s;
  s.t = host_time;
  s.frame = f.header.frame_number;
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const TiPoint& p = f.points[i];
    RadarDetection d;
    d.p_radar = Eigen::Vector3d(p.y, -p.x, p.z);  // TI: x right, y forward
    d.doppler_mps = p.velocity;
    if (i < f.side_info.size()) {
      d.snr_db = 0.1 * f.side_info[i].snr;
      d.noise_db = 0.1 * f.side_info[i].noise;
    }
    s.detections.push_back(d);
  }
  return s;
}

TlvFrame from_radar_scan(const RadarScan& scan, std::uint32_t platform) {
  TlvFrame f;
  f.header.platform = platform;
  f.header.frame_number = static_cast<std::uint32_t>(scan.frame);
  for (const auto& d : scan.detections) {
    f.points.push_back({static_cast<float>(-d.p_radar.y()), static_cast<float>(d.p_radar.x()),
                        static_cast<float>(d.p_radar.z()), static_cast<float>(d.doppler_mps)});
    f.side_info.push_back({static_cast<std::int16_t>(std::lround(10.0 * d.snr_db)),
                           static_cast<std::int16_t>(std::lround(10.0 * d.noise_db))});
  }
  f.header.num_detected_obj = static_cast<std::uint32_t>(f.points.size());
  return f;
}

std::vector<std::uint8_t> read_binary_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open file");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace mrio::hw
