// Radar .cfg (the file uploaded to the chip and read by the simulator): parsed, then derived and summarised
// as mrio simulate and mrio live do; each CLI line also through the upload pre-check.
#include <sstream>
#include <string>

#include "estimator/radar_config.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  const std::string text(fuzz::as_text(data, size));
  fuzz::refuse_cleanly([&] {
    std::istringstream in(text);
    const RadarConfig cfg = read_radar_cfg(in, "fuzz.cfg");
    (void)derive(cfg);
    (void)summarize(cfg);
  });
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) fuzz::refuse_cleanly([&] { (void)check_cfg_command(line); });
  return 0;
}
