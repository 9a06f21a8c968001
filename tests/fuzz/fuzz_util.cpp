#include "tests/fuzz/fuzz_util.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace mrio::fuzz {

const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* base = fs::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    std::string pattern = std::string(base) + "/mrio-fuzz-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("fuzz: cannot create a scratch folder in " + std::string(base));
    // Removed at exit so that long fuzzing runs and replays leave nothing behind.
    static const std::string keep = pattern;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(keep, ec);
    });
    return pattern;
  }();
  return dir;
}

std::string write_scratch(const std::string& name, std::string_view bytes) {
  const fs::path path = fs::path(scratch_dir()) / name;
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());
  return path.string();
}

void link_scratch(const std::string& name, const std::string& target) {
  const fs::path link = fs::path(scratch_dir()) / name;
  std::error_code ec;
  if (fs::is_symlink(link, ec)) return;
  fs::create_directories(link.parent_path());
  fs::create_symlink(target, link);
}

std::pair<std::string_view, std::string_view> split_at(std::string_view text, std::string_view marker) {
  const std::size_t at = text.find(marker);
  if (at == std::string_view::npos) return {text, {}};
  return {text.substr(0, at), text.substr(at + marker.size())};
}

void trace_refusal(const mrio::Error& e) {
  static const bool trace = std::getenv("MRIO_FUZZ_TRACE") != nullptr;
  if (trace) std::fprintf(stderr, "refused: %s\n", e.what());
}

void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz: property violated: %s\n", what.c_str());
  std::abort();
}

const char* source_dir() {
  return MRIO_SOURCE_DIR;
}

}  // namespace mrio::fuzz
