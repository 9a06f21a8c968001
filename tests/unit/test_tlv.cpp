#include <gtest/gtest.h>

#include <random>

#include "hardware/tlv.hpp"

namespace mrio::hw {
namespace {

const std::string kRealStream = std::string(MRIO_SOURCE_DIR) + "/../shared/data/real/xwr68xx_oob_sdk3.3.dat";

std::vector<std::uint32_t> frame_numbers(const std::vector<TlvFrame>& frames) {
  std::vector<std::uint32_t> out;
  for (const auto& f : frames) out.push_back(f.header.frame_number);
  return out;
}

TEST(Tlv, RealTiStreamDecodesCompletely) {
  // GIVEN TI's out-of-box demo recording (IWR6843, SDK 3.3, 2D, 79,360 bytes)
  const auto bytes = read_binary_file(kRealStream);
  TlvParserStats st;
  std::vector<std::string> errors;
  const auto frames = parse_tlv_stream(bytes, &st, &errors);
  // THEN every frame decodes, with no resync, consecutive frame numbers, and the file's contents
  ASSERT_EQ(frames.size(), 101u);
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_EQ(st.bad_frames, 0u);
  EXPECT_EQ(st.skipped_bytes, 0u);
  EXPECT_EQ(st.frame_gaps, 0u);
  EXPECT_EQ(frames.front().header.frame_number, 209u);
  EXPECT_EQ(frames.back().header.frame_number, 309u);
  for (std::size_t i = 1; i < frames.size(); ++i)
    EXPECT_EQ(frames[i].header.frame_number, frames[i - 1].header.frame_number + 1);
  std::size_t points = 0, empty = 0, max_points = 0;
  double snr_min = 1e9, snr_max = -1e9;
  for (const auto& f : frames) {
    EXPECT_EQ(f.header.platform, 0xA6843u);
    EXPECT_EQ(f.header.version, 0x03030002u);
    points += f.points.size();
    max_points = std::max(max_points, f.points.size());
    if (f.points.empty()) {
      ++empty;
      EXPECT_TRUE(f.side_info.empty());  // empty frames carry a zero-length type 1 and no type 7
    } else {
      ASSERT_EQ(f.side_info.size(), f.points.size());
    }
    for (const auto& s : f.side_info) {
      snr_min = std::min(snr_min, 0.1 * s.snr);
      snr_max = std::max(snr_max, 0.1 * s.snr);
    }
    for (const auto& p : f.points) EXPECT_EQ(p.z, 0.0f);  // the configuration was 2D
  }
  EXPECT_EQ(points, 825u);
  EXPECT_EQ(empty, 4u);
  EXPECT_EQ(max_points, 23u);
  EXPECT_DOUBLE_EQ(snr_min, 15.0);
  EXPECT_DOUBLE_EQ(snr_max, 52.5);
}

// Byte offsets of each frame in the real stream.
std::vector<std::uint64_t> offsets(const std::vector<TlvFrame>& frames) {
  std::vector<std::uint64_t> o;
  for (const auto& f : frames) o.push_back(f.byte_offset);
  return o;
}

TEST(Tlv, FlippedHeaderByteLosesOnlyThatFrame) {
  auto bytes = read_binary_file(kRealStream);
  const auto clean = parse_tlv_stream(bytes);
  const auto off = offsets(clean);
  bytes[off[40] + 13] ^= 0x5A;  // totalPacketLen of frame 249
  TlvParserStats st;
  const auto frames = parse_tlv_stream(bytes, &st);
  EXPECT_EQ(frames.size(), 100u);
  EXPECT_EQ(st.bad_frames, 1u);
  EXPECT_EQ(st.frame_gaps, 1u);
  auto nums = frame_numbers(frames);
  EXPECT_EQ(std::count(nums.begin(), nums.end(), 249u), 0);
}

TEST(Tlv, FlippedPointTlvLengthLosesOnlyThatFrame) {
  auto bytes = read_binary_file(kRealStream);
  const auto off = offsets(parse_tlv_stream(bytes));
  bytes[off[10] + 44] ^= 0x01;  // length of the first TLV of frame 219
  const auto frames = parse_tlv_stream(bytes);
  EXPECT_EQ(frames.size(), 100u);
}

TEST(Tlv, CutFrameLosesOnlyThatFrame) {
  auto bytes = read_binary_file(kRealStream);
  const auto off = offsets(parse_tlv_stream(bytes));
  // Cut frame 259 short by 200 bytes (a dropped UART chunk).
  bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(off[51] - 200),
              bytes.begin() + static_cast<std::ptrdiff_t>(off[51]));
  TlvParserStats st;
  std::vector<std::string> errors;
  const auto frames = parse_tlv_stream(bytes, &st, &errors);
  EXPECT_EQ(frames.size(), 100u);
  auto nums = frame_numbers(frames);
  EXPECT_EQ(std::count(nums.begin(), nums.end(), 259u), 0);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors.front().find("cut off"), std::string::npos) << errors.front();
  EXPECT_NE(errors.front().find("byte " + std::to_string(off[50])), std::string::npos) << errors.front();
}

TEST(Tlv, GarbageBetweenFramesLosesNothingAndGarbageInsideLosesOne) {
  auto bytes = read_binary_file(kRealStream);
  const auto off = offsets(parse_tlv_stream(bytes));
  std::mt19937 rng(9);
  std::vector<std::uint8_t> junk(77);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
  auto between = bytes;
  between.insert(between.begin() + static_cast<std::ptrdiff_t>(off[30]), junk.begin(), junk.end());
  TlvParserStats st;
  EXPECT_EQ(parse_tlv_stream(between, &st).size(), 101u);
  EXPECT_EQ(st.skipped_bytes, 77u);
  auto inside = bytes;
  inside.insert(inside.begin() + static_cast<std::ptrdiff_t>(off[30] + 100), junk.begin(), junk.end());
  EXPECT_EQ(parse_tlv_stream(inside).size(), 100u);
}

TEST(Tlv, StreamingByteByByteGivesTheSameFrames) {
  const auto bytes = read_binary_file(kRealStream);
  const auto whole = parse_tlv_stream(bytes);
  TlvStreamParser p;
  std::vector<TlvFrame> frames;
  for (std::uint8_t b : bytes) {
    p.feed(&b, 1);
    while (auto f = p.next()) frames.push_back(std::move(*f));
  }
  ASSERT_EQ(frames.size(), whole.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].points, whole[i].points);
    EXPECT_EQ(frames[i].byte_offset, whole[i].byte_offset);
  }
}

TEST(Tlv, EncoderRoundTripsTheRealFramesAndOurScans) {
  const auto frames = parse_tlv_stream(read_binary_file(kRealStream));
  for (const auto& f : frames) {
    const auto enc = encode_tlv_frame(f);
    EXPECT_EQ(enc.size() % 32, 0u);
    const auto back = parse_tlv_stream(enc);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].points, f.points);
    EXPECT_EQ(back[0].side_info, f.side_info);
    EXPECT_EQ(back[0].range_profile, f.range_profile);
    EXPECT_EQ(back[0].stats, f.stats);
    EXPECT_EQ(back[0].header.frame_number, f.header.frame_number);
  }
  // Our frame: x forward, y left. TI: x right, y forward.
  RadarScan s;
  s.frame = 7;
  RadarDetection d;
  d.p_radar = Eigen::Vector3d(3.0, 1.0, 0.5);
  d.doppler_mps = -0.4;
  d.snr_db = 21.3;
  d.noise_db = 55.1;
  s.detections = {d};
  const TlvFrame f = from_radar_scan(s);
  EXPECT_FLOAT_EQ(f.points[0].x, -1.0f);
  EXPECT_FLOAT_EQ(f.points[0].y, 3.0f);
  const RadarScan back = to_radar_scan(parse_tlv_stream(encode_tlv_frame(f))[0], 123);
  ASSERT_EQ(back.detections.size(), 1u);
  EXPECT_LT((back.detections[0].p_radar - d.p_radar).norm(), 1e-6);
  EXPECT_NEAR(back.detections[0].doppler_mps, -0.4, 1e-6);
  EXPECT_NEAR(back.detections[0].snr_db, 21.3, 0.05);
  EXPECT_EQ(back.frame, 7u);
  EXPECT_EQ(back.t, 123);
}

}  // namespace
}  // namespace mrio::hw
