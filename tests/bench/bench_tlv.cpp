// TLV parser throughput on the real TI recording, against the 921,600-baud line rate (92.16 kB/s).
//   build/bin/bench_tlv
#include <benchmark/benchmark.h>

#include "hardware/tlv.hpp"

namespace {

void BM_TlvParse(benchmark::State& state) {
  const auto bytes =
      mrio::hw::read_binary_file(std::string(MRIO_SOURCE_DIR) + "/../shared/data/real/xwr68xx_oob_sdk3.3.dat");
  std::size_t frames = 0;
  for (auto _ : state) {
    const auto f = mrio::hw::parse_tlv_stream(bytes);
    frames += f.size();
    benchmark::DoNotOptimize(f);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["x_line_rate"] =
      benchmark::Counter(static_cast<double>(state.iterations() * bytes.size()) / 92160.0, benchmark::Counter::kIsRate);
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TlvParse);

}  // namespace

BENCHMARK_MAIN();
