// Xsens Xbus / MTData2 byte stream, fed in chunks whose sizes come from the input; every sample that comes
// out must convert to an IMU sample or be refused as incomplete.
#include <vector>

#include "hardware/xsens.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  if (size == 0) return 0;
  hw::XsensParser parser;
  const std::size_t chunk = 1 + data[0] % 61;
  std::size_t samples = 0;
  for (std::size_t at = 1; at < size; at += chunk) {
    parser.feed(data + at, std::min(chunk, size - at));
    while (auto s = parser.next()) {
      ++samples;
      fuzz::refuse_cleanly([&] { (void)hw::to_imu_sample(*s, static_cast<TimeNs>(samples)); });
    }
    while (auto m = parser.next_control()) {
      if (m->mid == hw::xbus::kSetOutputConfiguration || m->mid == hw::xbus::kSetOutputConfiguration + 1) fuzz::refuse_cleanly([&] { (void)hw::decode_output_configuration(m->data); });
    }
  }
  return 0;
}
