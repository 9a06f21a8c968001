// One file of a dataset folder replaced by the input, the others those of a small valid dataset: the first
// byte picks the file (dataset.yaml, imu.csv, radar_frames.csv, radar.csv, groundtruth.tum). The folder is
// read as mrio run and mrio check read it; on a refusal it is repaired as mrio check --repair does and
// read again.
#include <array>
#include <filesystem>
#include <string>

#include "estimator/dataset.hpp"
#include "estimator/text_io.hpp"
#include "tests/fuzz/fuzz_util.hpp"

namespace {

using namespace mrio;

constexpr std::array<const char*, 5> kFiles = {"dataset.yaml", "imu.csv", "radar_frames.csv", "radar.csv",
                                               "groundtruth.tum"};

// A small valid dataset (tests/fuzz/dataset: the first frames of a simulated one, see make-corpus) is
// the template every input replaces one file of.
std::string template_dir() {
  return std::string(fuzz::source_dir()) + "/tests/fuzz/dataset";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  if (size == 0) return 0;
  // The folder is restored from the template (held in memory) only where the last input changed it
  // (speed: most inputs edit one file and are refused without a repair). Written with streams, not
  // std::filesystem::copy, which fails with EINTR when libFuzzer's timer signal lands mid-copy.
  const std::string dir = fuzz::scratch_dir() + "/dataset";
  static const std::array<std::string, kFiles.size()> originals = [] {
    std::array<std::string, kFiles.size()> o;
    for (std::size_t i = 0; i < kFiles.size(); ++i) o[i] = read_text_file(template_dir() + "/" + kFiles[i]);
    return o;
  }();
  static bool whole_folder_dirty = true;
  static int dirty_file = -1;
  if (whole_folder_dirty) {
    fs::remove_all(dir);
    for (std::size_t i = 0; i < kFiles.size(); ++i) fuzz::write_scratch(std::string("dataset/") + kFiles[i], originals[i]);
  } else if (dirty_file >= 0) {
    fuzz::write_scratch(std::string("dataset/") + kFiles[dirty_file], originals[dirty_file]);
  }
  const int file = data[0] % static_cast<int>(kFiles.size());
  fuzz::write_scratch(std::string("dataset/") + kFiles[file], fuzz::as_text(data + 1, size - 1));
  dirty_file = file;
  whole_folder_dirty = false;
  try {
    (void)read_dataset(dir);
  } catch (const Error&) {
    whole_folder_dirty = true;  // the repair may cut any file
    fuzz::refuse_cleanly([&] {
      (void)repair_dataset_tail(dir);
      (void)read_dataset(dir);
    });
  }
  return 0;
}
