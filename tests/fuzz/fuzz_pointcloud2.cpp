// The PointCloud2 decoding of mrio import-rosbag: a sensor_msgs/PointCloud2 as the bag reader hands it over
// (layout fields, a field list and the data blob) built from the input, decoded into a scan. A malformed
// message must come back as a reason, never as a read outside the blob.
#include <cstring>
#include <string>

#include "hardware/rosbag_import.hpp"
#include "tests/fuzz/fuzz_util.hpp"

namespace {
// Consumes little-endian integers and strings from the front of the input.
struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  std::uint32_t u32() {
    std::uint32_t v = 0;
    const std::size_t k = std::min<std::size_t>(4, n);
    std::memcpy(&v, p, k);
    p += k;
    n -= k;
    return v;
  }
  std::uint8_t u8() { return n ? (--n, *p++) : 0; }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  Reader r{data, size};
  hw::rosbag_raw::Cloud c;
  c.height = r.u32();
  c.width = r.u32();
  c.point_step = r.u32();
  c.row_step = r.u32();
  c.big_endian = r.u8() & 1;
  const int fields = r.u8() % 9;
  // ti_mmwave_rospkg's names, reve's rio names (the other layout decode_point_cloud reads), and others.
  static const char* const kNames[] = {"x",   "y", "z", "velocity", "intensity", "noise", "rgb", "", "v_doppler_mps",
                                       "snr_db", "noise_db"};
  for (int i = 0; i < fields; ++i) {
    hw::rosbag_raw::Field f;
    f.name = kNames[r.u8() % 11];
    f.offset = r.u32();
    f.datatype = r.u8();
    f.count = r.u32();
    c.fields.push_back(f);
  }
  c.data.assign(r.p, r.p + r.n);
  RadarScan scan;
  std::size_t non_finite = 0;
  const std::string why = hw::decode_point_cloud(c, scan, non_finite);
  if (!why.empty() && !scan.detections.empty()) fuzz::fail("a refused cloud left detections behind");
  return 0;
}
