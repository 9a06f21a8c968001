#include "estimator/data_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "estimator/error.hpp"

namespace mrio {
namespace {

namespace fs = std::filesystem;

constexpr const char* kEnv = "MRIO_DATA_DIR";

// Set once by a host module at load time, read afterwards.
std::string& default_dir() {
  static std::string dir;
  return dir;
}

// <folder of the running program>/../share/mrio, from /proc/self/exe (the real file, links resolved);
// empty where the kernel does not say.
fs::path beside_program() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  return (exe.parent_path().parent_path() / "share" / "mrio").lexically_normal();
}

// The folder, or an explanation of why there is none.
std::optional<std::string> locate(std::string* why) {
  std::error_code ec;
  if (const char* env = std::getenv(kEnv); env != nullptr && *env != '\0') {
    if (fs::is_directory(env, ec)) return std::string(env);
    if (why) *why = std::string(kEnv) + "=" + env + " is not a folder";
    return std::nullopt;
  }
  const fs::path p = default_dir().empty() ? beside_program() : fs::path(default_dir());
  if (!p.empty() && fs::is_directory(p, ec)) return p.string();
  if (why) {
    *why = std::string(kEnv) + " is not set and " + (p.empty() ? std::string("the program's own path is unknown") :
                                                                    p.string() + " is not a folder");
  }
  return std::nullopt;
}

}  // namespace

void set_default_data_dir(const std::string& dir) {
  default_dir() = dir;
}

std::string shipped_data_dir() {
  std::string why;
  if (auto d = locate(&why)) return *d;
  throw Error("the shipped data files (models, radar configs, scenes) were not found: " + why +
              "; set MRIO_DATA_DIR to the share/mrio folder of an install, or to build/share/mrio of a build");
}

std::string shipped_file(const std::string& relative) {
  const std::string dir = shipped_data_dir();
  const fs::path p = fs::path(dir) / relative;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    throw Error("shipped data file " + relative + " not found in " + dir +
                " (the data folder: MRIO_DATA_DIR, else share/mrio beside the program's bin/)");
  }
  return p.string();
}

std::optional<std::string> find_shipped_file(const std::string& relative) {
  const auto dir = locate(nullptr);
  if (!dir) return std::nullopt;
  const fs::path p = fs::path(*dir) / relative;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  return p.string();
}

}  // namespace mrio
