#pragma once
/// How long-running library calls (simulate, run_dataset) report how far they are: `done` of `total`
/// units (frames, scans). An empty function reports nothing. It may be called from several threads.
#include <cstddef>
#include <functional>

namespace mrio {

using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

}  // namespace mrio
