// Scene YAML with an OBJ mesh it may refer to: the input is the scene file, then a line "#---obj---", then
// the mesh (written as meshes/fuzz.obj beside it; the shipped meshes are there too).
#include <filesystem>
#include <string>

#include "estimator/text_io.hpp"
#include "sim/scene.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  namespace fs = std::filesystem;
  static const bool meshes_ready = [] {
    // Streams, not std::filesystem::copy_file, which fails with EINTR under libFuzzer's timer signal.
    for (const char* m : {"chair.obj", "trolley.obj"})
      fuzz::write_scratch(std::string("scene/meshes/") + m,
                          read_text_file((fs::path(fuzz::source_dir()) / "scenes/meshes" / m).string()));
    return true;
  }();
  (void)meshes_ready;
  const auto [yaml, obj] = fuzz::split_at(fuzz::as_text(data, size), "\n#---obj---\n");
  fuzz::write_scratch("scene/meshes/fuzz.obj", obj);
  const std::string path = fuzz::write_scratch("scene/scene.yaml", yaml);
  fuzz::refuse_cleanly([&] { (void)sim::load_scene(path); });
  return 0;
}
