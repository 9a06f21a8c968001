#include "tests/support/scenario_cache.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "tools/sweep/dataset_cache.hpp"

namespace mrio::test {
namespace {

namespace fs = std::filesystem;

constexpr char kFramesMagic[] = "mrio test frames 2\n";

template <typename T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
bool get(std::istream& in, T& v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&v), sizeof v));
}

/// "size mtime_ns" of a file the simulation's bytes depend on.
std::string stamp(const char* path) {
  struct stat st {};
  if (::stat(path, &st) != 0)
    throw std::runtime_error(std::string("cannot stat ") + path + ": " + std::strerror(errno));
  return std::to_string(st.st_size) + " " +
         std::to_string(static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec);
}

/// Holds an exclusive lock on `path` (created if need be) while alive.
class FileLock {
 public:
  explicit FileLock(const std::string& path) : fd_(::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0)
      throw std::runtime_error("cannot lock " + path + ": " + std::strerror(errno));
  }
  ~FileLock() { ::close(fd_); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

}  // namespace

std::string cache_key(const std::string& scenario_file) {
  return sweep::DatasetCache::key(scenario_file, sim::load_scenario(scenario_file).seed,
                                  "simulator " + stamp(MRIO_SIM_LIBRARY) + ", estimator " +
                                      stamp(MRIO_ESTIMATOR_LIBRARY) + ", 2 threads, " +
                                      std::string(kFramesMagic, sizeof kFramesMagic - 2));
}

void write_frames(const std::string& path, const std::string& key, const sim::SimulationResult& r) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream o(tmp, std::ios::binary);
    o.write(kFramesMagic, sizeof kFramesMagic - 1);
    put(o, static_cast<std::uint64_t>(key.size()));
    o.write(key.data(), static_cast<std::streamsize>(key.size()));
    put(o, static_cast<std::uint64_t>(r.frames.size()));
    for (const sim::RadarFrame& f : r.frames) {
      put(o, f.rays);
      put(o, f.secondary_rays);
      put(o, static_cast<std::uint64_t>(f.range_true_m.size()));
      for (std::size_t i = 0; i < f.range_true_m.size(); ++i)
        for (double v : {f.p_true_radar[i].x(), f.p_true_radar[i].y(), f.p_true_radar[i].z(), f.range_true_m[i]})
          put(o, v);
    }
    if (!o) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

bool read_frames(const std::string& path, const std::string& key, sim::SimulationResult& r) {
  std::ifstream in(path, std::ios::binary);
  std::string magic(sizeof kFramesMagic - 1, '\0'), k;
  if (!in.read(magic.data(), static_cast<std::streamsize>(magic.size())) || magic != kFramesMagic) return false;
  std::uint64_t n_key = 0, frames = 0;
  if (!get(in, n_key) || n_key != key.size()) return false;
  k.resize(n_key);
  if (!in.read(k.data(), static_cast<std::streamsize>(n_key)) || k != key) return false;
  if (!get(in, frames) || frames != r.dataset.radar.size()) return false;
  r.frames.assign(frames, {});
  for (std::size_t j = 0; j < frames; ++j) {
    sim::RadarFrame& f = r.frames[j];
    f.scan = r.dataset.radar[j];
    std::uint64_t n = 0;
    if (!get(in, f.rays) || !get(in, f.secondary_rays) || !get(in, n) || n != f.scan.detections.size()) return false;
    f.p_true_radar.resize(n);
    f.range_true_m.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      for (double* v : {&f.p_true_radar[i].x(), &f.p_true_radar[i].y(), &f.p_true_radar[i].z(), &f.range_true_m[i]})
        if (!get(in, *v)) return false;
  }
  return in.peek() == std::char_traits<char>::eof();
}

sim::SimulationResult cached_simulation(const std::string& scenario_file) {
  const std::string key = cache_key(scenario_file);
  const std::string name = fs::path(scenario_file).stem().string();
  const fs::path dir = fs::path(MRIO_BINARY_DIR) / "test_cache" / "scenarios";
  fs::create_directories(dir);
  const std::string entry_name = name + "_" + std::to_string(sweep::fnv1a64(key));
  const fs::path entry = dir / entry_name;
  const FileLock lock((dir / (entry_name + ".lock")).string());
  sim::SimulationResult r;
  try {
    if (fs::exists(entry / "frames.bin")) {
      r.dataset = read_dataset((entry / "dataset").string());
      if (read_frames((entry / "frames.bin").string(), key, r)) return r;
    }
  } catch (const Error&) {
    // a damaged dataset: simulated again below
  }
  r = sim::simulate(sim::load_scenario(scenario_file), 2);
  const fs::path tmp = dir / (entry_name + ".tmp" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  write_dataset((tmp / "dataset").string(), r.dataset);
  write_frames((tmp / "frames.bin").string(), key, r);
  fs::remove_all(entry);
  fs::rename(tmp, entry);
  // An older build's or an edited scenario's entry is never read again: only the newest stays. (Entries are
  // NAME_HASH: a scenario whose name extends this one's has a '_' after NAME_.)
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(name + "_", 0) == 0 && f.find('_', name.size() + 1) == std::string::npos &&
        f.rfind(entry_name, 0) != 0) {
      std::error_code ec;
      fs::remove_all(e.path(), ec);
    }
  }
  return r;
}

}  // namespace mrio::test
