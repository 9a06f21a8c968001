// TUM trajectory file (ground truth, estimates, the ekf_rio reference): read, then interpolated at the
// first and last stamps and midway, as mrio eval associates poses.
#include <sstream>
#include <string>

#include "estimator/trajectory.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  fuzz::refuse_cleanly([&] {
    std::istringstream in{std::string(fuzz::as_text(data, size))};
    const Trajectory t = read_tum(in, "fuzz.tum");
    if (t.empty()) return;
    const TimeNs a = t[0].t, b = t[t.size() - 1].t;
    for (TimeNs q : {a, b, a + (b - a) / 2}) (void)t.interpolate(q);
  });
  return 0;
}
