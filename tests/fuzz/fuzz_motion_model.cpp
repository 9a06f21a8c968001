// Learned motion-model file (docs/motion-model-format.md). When the first input byte is odd the last four
// bytes are replaced by the FNV-1a checksum of the rest, so that mutations get past the checksum into the
// header and block parsing; a model that loads must also run one prediction.
#include <string>
#include <vector>

#include "estimator/lstm_motion.hpp"
#include "tests/fuzz/fuzz_util.hpp"

namespace {
std::uint32_t fnv1a(const std::string& s, std::size_t n) {
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<std::uint8_t>(s[i])) * 16777619u;
  return h;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrio;
  if (size == 0) return 0;
  std::string bytes(fuzz::as_text(data + 1, size - 1));
  if ((data[0] & 1) && bytes.size() >= 4) {
    const std::uint32_t h = fnv1a(bytes, bytes.size() - 4);
    for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<char>((h >> (8 * i)) & 0xFF);
  }
  const std::string path = fuzz::write_scratch("model.mrio", bytes);
  fuzz::refuse_cleanly([&] {
    const LstmMotionNet net = read_lstm_model(path);
    const std::vector<Eigen::VectorXd> window(static_cast<std::size_t>(net.window),
                                              Eigen::VectorXd::Constant(net.input_dim, 0.1));
    const Eigen::VectorXd out = net.predict(window, Eigen::VectorXd::Zero(net.extra_dim));
    if (out.size() != net.output_dim) fuzz::fail("prediction has the wrong size");
  });
  return 0;
}
