#pragma once
/// Xsens MTi live output: Xbus MTData2 messages (big-endian): preamble 0xFA, bus id 0xFF, message id 0x36,
/// a length byte (0xFF: a 2-byte extended length follows), packets of {uint16 data id, uint8 size, data},
/// and a checksum making the sum of every byte after the preamble 0 mod 256 (REFERENCE.md section 4).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "estimator/types.hpp"

namespace mrio::hw {

/// One decoded MTData2 message (fields present when the message carried them).
struct XsensSample {
  std::optional<std::uint16_t> packet_counter;    ///< 0x1020
  std::optional<std::uint32_t> sample_time_fine;  ///< 0x1060, 10 kHz ticks
  std::optional<Eigen::Vector3d> acceleration;    ///< 0x4020 [m/s^2]
  std::optional<Eigen::Vector3d> rate_of_turn;    ///< 0x8020 [rad/s]
  std::uint64_t byte_offset = 0;
};

struct XsensParserStats {
  std::uint64_t messages = 0, bad_checksums = 0, skipped_bytes = 0, other_messages = 0, counter_gaps = 0;
};

/// Incremental Xbus parser; resyncs on the preamble after a bad checksum or garbage.
class XsensParser {
 public:
  void feed(const std::uint8_t* data, std::size_t n);
  std::optional<XsensSample> next();
  const XsensParserStats& stats() const { return stats_; }

 private:
  std::vector<std::uint8_t> buf_;
  std::uint64_t offset_ = 0;
  std::optional<std::uint16_t> last_counter_;
  XsensParserStats stats_;
};

/// Encodes an MTData2 message with the fields present (float32 precision), for the emulator and tests.
std::vector<std::uint8_t> encode_mtdata2(const XsensSample& sample);

/// An IMU sample from a message carrying acceleration and rate of turn, at host time t.
std::optional<ImuSample> to_imu_sample(const XsensSample& s, TimeNs t);

}  // namespace mrio::hw
