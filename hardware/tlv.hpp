#pragma once
/// The TI mmWave SDK 3.x out-of-box demo data-port stream: frames of a 40-byte header behind the magic
/// word 02 01 04 03 06 05 08 07, then TLVs, padded to a multiple of 32 bytes (REFERENCE.md section 2).
/// An incremental parser that validates every field, resyncs after garbage or a cut-off frame and counts
/// what it lost; an encoder for the emulator and tests; conversion to RadarScan in our radar frame.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "estimator/types.hpp"

namespace mrio::hw {

/// The fixed part of every frame (all little-endian uint32 after the 8-byte magic).
struct TlvFrameHeader {
  std::uint32_t version = 0x03030002;
  std::uint32_t total_packet_len = 0;  ///< whole frame including header and padding, a multiple of 32
  std::uint32_t platform = 0xA1843;
  std::uint32_t frame_number = 0;
  std::uint32_t time_cpu_cycles = 0;
  std::uint32_t num_detected_obj = 0;
  std::uint32_t num_tlvs = 0;
  std::uint32_t sub_frame_number = 0;
};

/// TLV type 1: a detected point in TI's frame (x right, y forward, z up) [m], radial velocity [m/s].
struct TiPoint {
  float x = 0, y = 0, z = 0, velocity = 0;
  bool operator==(const TiPoint&) const = default;
};

/// TLV type 7: side info in units of 0.1 dB.
struct TiSideInfo {
  std::int16_t snr = 0, noise = 0;
  bool operator==(const TiSideInfo&) const = default;
};

/// One decoded frame.
struct TlvFrame {
  TlvFrameHeader header;
  std::vector<TiPoint> points;
  std::vector<TiSideInfo> side_info;                  ///< empty when the frame carried no type 7
  std::vector<std::uint16_t> range_profile;           ///< type 2, Q9 log magnitude per bin
  std::vector<std::uint16_t> noise_profile;           ///< type 3
  std::optional<std::array<std::uint32_t, 6>> stats;  ///< type 6
  std::vector<std::uint32_t> skipped_types;           ///< TLVs not decoded (heat maps, temperature, ...)
  std::uint64_t byte_offset = 0;                      ///< where its magic word started in the stream
};

/// What the parser went through.
struct TlvParserStats {
  std::uint64_t bytes = 0;          ///< fed in total
  std::uint64_t frames = 0;         ///< decoded
  std::uint64_t bad_frames = 0;     ///< candidates behind a magic word that failed validation (dropped)
  std::uint64_t skipped_bytes = 0;  ///< bytes discarded while hunting for the next magic word
  std::uint64_t frame_gaps = 0;     ///< frame numbers missing between consecutive decoded frames
};

/// Incremental parser: feed bytes as they arrive, take frames as they complete.
class TlvStreamParser {
 public:
  /// Largest frame accepted (the demo's bound; a bad length beyond it is a damaged header) [bytes].
  static constexpr std::uint32_t kMaxFrameBytes = 1u << 20;

  void feed(const std::uint8_t* data, std::size_t n);
  void feed(const std::vector<std::uint8_t>& bytes) { feed(bytes.data(), bytes.size()); }
  /// The next complete frame, if one is buffered.
  std::optional<TlvFrame> next();
  /// At end of stream: whatever is left is an incomplete frame; counts it and clears the buffer.
  void finish();

  const TlvParserStats& stats() const { return stats_; }
  /// One line per problem, with the byte offset in the stream ("byte 1536: frame 211: ...").
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  bool validate(const std::uint8_t* p, std::size_t avail, TlvFrame& out, std::string& why, bool& need_more) const;
  void drop(std::size_t n);

  std::vector<std::uint8_t> buf_;
  std::size_t start_ = 0;     // first unconsumed byte in buf_
  std::uint64_t offset_ = 0;  // stream offset of buf_[start_]
  std::optional<std::uint32_t> last_frame_;
  TlvParserStats stats_;
  std::vector<std::string> errors_;
};

/// Decodes a whole byte stream (a TI visualizer .dat recording).
std::vector<TlvFrame> parse_tlv_stream(const std::vector<std::uint8_t>& bytes, TlvParserStats* stats = nullptr,
                                       std::vector<std::string>* errors = nullptr);

/// Encodes a frame as the chip sends it (header fields recomputed: length, counts; padded to 32 bytes).
std::vector<std::uint8_t> encode_tlv_frame(const TlvFrame& frame);

/// TI frame (x right, y forward, z up) to ours (x forward, y left, z up); SNR and noise to dB.
RadarScan to_radar_scan(const TlvFrame& frame, TimeNs host_time);
/// Ours back to a TLV frame (points and side info), for the emulator.
TlvFrame from_radar_scan(const RadarScan& scan, std::uint32_t platform = 0xA1843);

/// Reads a whole file into bytes; throws Error naming the path on failure.
std::vector<std::uint8_t> read_binary_file(const std::string& path);

}  // namespace mrio::hw
