// Kalibr imu.yaml (mrio import-rosbag --imu-yaml): read as the command reads it; what reads must write back
// (write_kalibr_imu) and read again to the same noise.
#include <string>

#include "estimator/dataset.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  const std::string path = fuzz::write_scratch("kalibr/imu.yaml", fuzz::as_text(data, size));
  fuzz::refuse_cleanly([&] {
    const ImuNoise n = read_kalibr_imu(path);
    const std::string again = fuzz::scratch_dir() + "/kalibr/written.yaml";
    write_kalibr_imu(again, n);
    if (!(read_kalibr_imu(again) == n)) fuzz::fail("the written imu.yaml does not read back to the same noise");
  });
  return 0;
}
