// Sweep files: the first input byte picks a sweep spec (read, expanded into settings and cells as mrio sweep
// does, each setting applied to the default configuration) or a cells.csv (read as a resume reads it). The
// spec's scenario paths resolve to the shipped scenarios.
#include <filesystem>
#include <string>

#include "tests/fuzz/fuzz_util.hpp"
#include "tools/sweep/sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  namespace fs = std::filesystem;
  if (size == 0) return 0;
  static const bool links = [] {
    // scratch/scenarios/sweeps/spec.yaml -> ../x.yaml -> ../scenes/..., as in the repository.
    for (const auto& e : fs::directory_iterator(fs::path(fuzz::source_dir()) / "scenarios"))
      if (e.path().extension() == ".yaml") fuzz::link_scratch("scenarios/" + e.path().filename().string(), e.path().string());
    fuzz::link_scratch("scenes", std::string(fuzz::source_dir()) + "/scenes");
    fuzz::link_scratch("hardware", std::string(fuzz::source_dir()) + "/hardware");
    return true;
  }();
  (void)links;
  const std::string_view body = fuzz::as_text(data + 1, size - 1);
  if (data[0] & 1) {
    const std::string path = fuzz::write_scratch("sweep/cells.csv", body);
    fuzz::refuse_cleanly([&] { (void)sweep::read_cells(path); });
    return 0;
  }
  const std::string path = fuzz::write_scratch("scenarios/sweeps/spec.yaml", body);
  fuzz::refuse_cleanly([&] {
    const sweep::Spec spec = sweep::read_spec(path);
    const auto settings = sweep::settings(spec);
    if (settings.size() > 5000) return;  // read_spec bounds the expansion (kMaxSettings); keep executions fast
    (void)sweep::cells(spec, settings.size());
    for (const auto& s : settings) (void)sweep::apply_setting(PipelineConfig{}, s);
    (void)sweep::spec_fingerprint(spec, settings);
  });
  return 0;
}
