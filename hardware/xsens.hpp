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
  std::optional<std::uint32_t> baro_pressure_pa;  ///< 0x3010 (XDI_BaroPressure, uint32) [Pa]
  std::uint64_t byte_offset = 0;
};

struct XsensParserStats {
  std::uint64_t messages = 0, bad_checksums = 0, skipped_bytes = 0, other_messages = 0, counter_gaps = 0;
};

/// Any other Xbus message (configuration commands and their acknowledgements, errors).
struct XbusMessage {
  std::uint8_t mid = 0;
  std::vector<std::uint8_t> data;
};

/// Xbus message ids used to configure an MTi (an acknowledgement is the command's id + 1).
namespace xbus {
constexpr std::uint8_t kGoToMeasurement = 0x10, kGoToConfig = 0x30, kSetOutputConfiguration = 0xC0, kMtData2 = 0x36,
                       kError = 0x42;
}  // namespace xbus

/// One entry of the output configuration: a data id at a rate.
struct XsensOutput {
  std::uint16_t data_id = 0;
  std::uint16_t rate_hz = 0;
  bool operator==(const XsensOutput&) const = default;
};

/// Incremental Xbus parser; resyncs on the preamble after a bad checksum or garbage. MTData2 messages come
/// out of next(); every other valid message met while next() parses is queued for next_control() (so drain
/// next() first).
class XsensParser {
 public:
  void feed(const std::uint8_t* data, std::size_t n);
  std::optional<XsensSample> next();
  std::optional<XbusMessage> next_control();
  const XsensParserStats& stats() const { return stats_; }

 private:
  std::vector<std::uint8_t> buf_;
  std::vector<XbusMessage> control_;
  std::uint64_t offset_ = 0;
  std::optional<std::uint16_t> last_counter_;
  XsensParserStats stats_;
};

/// Encodes an MTData2 message with the fields present (float32 precision), for the emulator and tests.
std::vector<std::uint8_t> encode_mtdata2(const XsensSample& sample);

/// Any Xbus message (preamble, bus id 0xFF, id, length, data, checksum).
std::vector<std::uint8_t> encode_xbus(std::uint8_t mid, const std::vector<std::uint8_t>& data);

/// SetOutputConfiguration's payload and back (big-endian {uint16 id, uint16 rate} pairs); decoding a
/// payload whose length is not a multiple of 4 returns nullopt.
std::vector<std::uint8_t> encode_output_configuration(const std::vector<XsensOutput>& outputs);
std::optional<std::vector<XsensOutput>> decode_output_configuration(const std::vector<std::uint8_t>& payload);

/// The outputs milli-rio needs: packet counter, sample time fine, acceleration, rate of turn, at rate_hz; and
/// the barometer (0x3010) at baro_rate_hz when that is not 0 (MTi-100 and 600 series; at most 50 Hz).
std::vector<XsensOutput> milli_rio_outputs(std::uint16_t rate_hz, std::uint16_t baro_rate_hz = 0);

class SerialPort;
/// Configures an MTi over its port: GoToConfig, SetOutputConfiguration(milli_rio_outputs(rate_hz)),
/// GoToMeasurement, each waiting up to timeout_ms for its acknowledgement (measurement data still arriving
/// is skipped). Throws Error naming the step on a timeout, an Xbus error reply (with its code) or an
/// acknowledged configuration that differs from the one sent.
void configure_xsens(SerialPort& port, std::uint16_t rate_hz, int timeout_ms = 1000, std::uint16_t baro_rate_hz = 0);

/// An IMU sample from a message carrying acceleration and rate of turn, at host time t.
std::optional<ImuSample> to_imu_sample(const XsensSample& s, TimeNs t);

}  // namespace mrio::hw
