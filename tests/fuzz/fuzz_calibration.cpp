// Calibration and configuration YAML: the first input byte picks the reve / ekf_rio platform calibration
// (mrio import-rosbag --calib), our calibration.yaml (mrio run --calibration) or a pipeline configuration
// (mrio run --config), each read as those commands read it; a configuration that reads must also write
// back to YAML that reads to the same configuration.
#include <string>

#include "estimator/runner.hpp"
#include "hardware/rosbag_import.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  if (size == 0) return 0;
  const std::string_view body = fuzz::as_text(data + 1, size - 1);
  switch (data[0] % 3) {
    case 0: {
      const std::string path = fuzz::write_scratch("calib/platform.yaml", body);
      fuzz::refuse_cleanly([&] { (void)hw::read_platform_calibration(path); });
      break;
    }
    case 1: {
      const std::string path = fuzz::write_scratch("calib/calibration.yaml", body);
      fuzz::refuse_cleanly([&] { (void)apply_calibration(read_calibration(path), PipelineConfig{}); });
      break;
    }
    default:
      fuzz::refuse_cleanly([&] {
        const PipelineConfig c = read_pipeline_config_text(std::string(body), "fuzz.yaml");
        const std::string yaml = pipeline_config_yaml(c);
        const PipelineConfig again = read_pipeline_config_text(yaml, "resolved.yaml");
        if (pipeline_config_yaml(again) != yaml) fuzz::fail("the resolved configuration does not read back");
      });
  }
  return 0;
}
