#pragma once
/// Shared pieces of the fuzz targets (tests/fuzz/README.md). A target's LLVMFuzzerTestOneInput feeds the
/// bytes to one of the project's own readers; the reader may refuse them only with mrio::Error (or a
/// documented return value). Anything else (another exception, a crash, a sanitizer report, a hang) is a
/// finding: exceptions are left to escape so that libFuzzer, and the replay test, report them.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "estimator/error.hpp"

namespace mrio::fuzz {

/// A private scratch folder for this process (under /dev/shm when it exists), created on first use.
const std::string& scratch_dir();

/// Writes `bytes` to scratch_dir()/name (a relative path; parent folders are created) and returns the path.
std::string write_scratch(const std::string& name, std::string_view bytes);

/// Makes scratch_dir()/name a symbolic link to `target` (once), so that a written input can refer to
/// shipped files by the relative paths the shipped inputs use (../scenes/..., ../hardware/...).
void link_scratch(const std::string& name, const std::string& target);

/// The input as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Splits `text` at the first `marker` (the marker dropped); the second part is empty when there is none.
std::pair<std::string_view, std::string_view> split_at(std::string_view text, std::string_view marker);

/// Prints a clean refusal when MRIO_FUZZ_TRACE is set (to see what a corpus input reaches).
void trace_refusal(const mrio::Error& e);

/// Runs `f`; an mrio::Error is the reader's clean refusal and is swallowed, anything else escapes.
template <typename F>
void refuse_cleanly(F&& f) {
  try {
    f();
  } catch (const mrio::Error& e) {
    trace_refusal(e);
  }
}

/// Aborts with a message: a property the target checks does not hold.
[[noreturn]] void fail(const std::string& what);

/// The repository root (for the shipped files a target's inputs refer to).
const char* source_dir();

}  // namespace mrio::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
