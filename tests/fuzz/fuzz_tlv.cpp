// TI mmWave data-port byte stream: the one-shot decoder and the streaming parser fed in chunks whose sizes
// come from the input. Both must agree on every frame, and every decoded frame must convert to a scan.
#include <vector>

#include "hardware/tlv.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  if (size == 0) return 0;
  const std::vector<std::uint8_t> bytes(data + 1, data + size);
  hw::TlvParserStats stats;
  std::vector<std::string> errors;
  const std::vector<hw::TlvFrame> whole = hw::parse_tlv_stream(bytes, &stats, &errors);

  hw::TlvStreamParser parser;
  std::vector<hw::TlvFrame> streamed;
  const std::size_t chunk = 1 + data[0] % 97;  // chunk boundaries anywhere, headers and TLVs split
  for (std::size_t at = 0; at < bytes.size(); at += chunk) {
    const std::size_t n = std::min(chunk, bytes.size() - at);
    parser.feed(bytes.data() + at, n);
    while (auto f = parser.next()) streamed.push_back(std::move(*f));
  }
  parser.finish();
  if (streamed.size() != whole.size())
    fuzz::fail("streaming gave " + std::to_string(streamed.size()) + " frames, one-shot " +
               std::to_string(whole.size()));
  for (std::size_t i = 0; i < whole.size(); ++i) {
    if (streamed[i].header.frame_number != whole[i].header.frame_number ||
        streamed[i].points.size() != whole[i].points.size())
      fuzz::fail("frame " + std::to_string(i) + " differs between streaming and one-shot");
    fuzz::refuse_cleanly([&] { (void)hw::to_radar_scan(whole[i], 0); });
  }
  return 0;
}
