// The trajectory formats mrio eval reads besides TUM: the input is the trajectory file (EuRoC CSV, KITTI
// poses, or anything the format detection must refuse), optionally followed by a line "#---times---" and
// a KITTI times.txt. Read as `mrio eval --gt FILE [--gt-times TIMES]` reads it (format detected), then
// interpolated as the association does.
#include <string>

#include "estimator/trajectory.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  const auto [poses, times] = fuzz::split_at(fuzz::as_text(data, size), "\n#---times---\n");
  const std::string path = fuzz::write_scratch("trajectory/poses.txt", poses);
  const std::string times_path = times.empty() ? "" : fuzz::write_scratch("trajectory/times.txt", times);
  fuzz::refuse_cleanly([&] {
    const Trajectory t = read_trajectory(path, TrajectoryFormat::kAuto, times_path);
    if (t.empty()) return;
    const TimeNs a = t[0].t, b = t[t.size() - 1].t;
    for (TimeNs q : {a, b, a + (b - a) / 2}) (void)t.interpolate(q);
  });
  return 0;
}
