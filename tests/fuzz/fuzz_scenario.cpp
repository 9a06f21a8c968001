// Scenario YAML as mrio simulate reads it (its scene and .cfg resolved through the same relative paths as the
// shipped scenarios use), then its trajectory planned and sampled, the step where unbounded input hung.
#include <string>

#include "sim/motion.hpp"
#include "sim/scenario.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  static const bool links = [] {
    fuzz::link_scratch("scenes", std::string(fuzz::source_dir()) + "/scenes");
    fuzz::link_scratch("hardware", std::string(fuzz::source_dir()) + "/hardware");
    return true;
  }();
  (void)links;
  const std::string path = fuzz::write_scratch("scenarios/fuzz.yaml", fuzz::as_text(data, size));
  fuzz::refuse_cleanly([&] {
    const sim::Scenario s = sim::load_scenario(path);
    const sim::MotionTrajectory motion(s.motion);
    for (int i = 0; i <= 8; ++i) (void)motion.state(motion.duration_s() * i / 8.0);
  });
  return 0;
}
