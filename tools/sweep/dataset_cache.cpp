#include "tools/sweep/dataset_cache.hpp"

#include <elf.h>
#include <link.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"
#include "sim/scenario.hpp"

namespace mrio::sweep {

namespace fs = std::filesystem;

namespace {

constexpr int kCacheVersion = 1;

std::string hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string file_line(const std::string& what, const std::string& path) {
  return what + " " + path + " " + hex64(fnv1a64(read_text_file(path))) + "\n";
}

/// Every `file:` scalar of a scene YAML (its meshes), resolved as load_scene resolves them.
void scene_files(const YAML::Node& n, const fs::path& dir, std::vector<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      if (kv.first.IsScalar() && kv.first.Scalar() == "file" && kv.second.IsScalar()) {
        const fs::path f(kv.second.Scalar());
        out.push_back((f.is_absolute() ? f : dir / f).string());
      } else {
        scene_files(kv.second, dir, out);
      }
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) scene_files(e, dir, out);
  }
}

/// The GNU build id of the loaded object that holds this code (mrio, or a library linking the sweep).
std::string build_id() {
  struct Search {
    std::uintptr_t code;
    std::string id;
  } search{reinterpret_cast<std::uintptr_t>(&build_id), ""};
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) -> int {
        auto* s = static_cast<Search*>(data);
        bool mine = false;
        for (int i = 0; i < info->dlpi_phnum; ++i) {
          const ElfW(Phdr)& ph = info->dlpi_phdr[i];
          const std::uintptr_t lo = info->dlpi_addr + ph.p_vaddr;
          if (ph.p_type == PT_LOAD && s->code >= lo && s->code < lo + ph.p_memsz) mine = true;
        }
        if (!mine) return 0;
        for (int i = 0; i < info->dlpi_phnum; ++i) {
          const ElfW(Phdr)& ph = info->dlpi_phdr[i];
          if (ph.p_type != PT_NOTE) continue;
          const auto* p = reinterpret_cast<const unsigned char*>(info->dlpi_addr + ph.p_vaddr);
          const unsigned char* end = p + ph.p_memsz;
          auto align4 = [](std::size_t n) { return (n + 3) & ~std::size_t{3}; };
          while (p + sizeof(ElfW(Nhdr)) <= end) {
            const auto* nh = reinterpret_cast<const ElfW(Nhdr)*>(p);
            const unsigned char* name = p + sizeof(ElfW(Nhdr));
            const unsigned char* desc = name + align4(nh->n_namesz);
            if (desc + nh->n_descsz > end) break;
            if (nh->n_type == NT_GNU_BUILD_ID && nh->n_namesz == 4 && std::string_view(reinterpret_cast<const char*>(name), 3) == "GNU") {
              for (std::size_t k = 0; k < nh->n_descsz; ++k) {
                char b[3];
                std::snprintf(b, sizeof b, "%02x", desc[k]);
                s->id += b;
              }
              return 1;
            }
            p = desc + align4(nh->n_descsz);
          }
        }
        return 1;  // our object, without a build id
      },
      &search);
  return search.id;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : bytes) h = (h ^ ch) * 1099511628211ULL;
  return h;
}

std::string program_id() {
  static const std::string id = [] {
    const std::string b = build_id();
    if (!b.empty()) return "build-id " + b;
    return "exe " + hex64(fnv1a64(read_text_file("/proc/self/exe")));
  }();
  return id;
}

DatasetCache::DatasetCache(std::string dir) : dir_(std::move(dir)) {}

std::string DatasetCache::key(const std::string& scenario_file, std::uint64_t seed, const std::string& simulated_by) {
  const sim::Scenario s = sim::load_scenario(scenario_file);
  std::string k = "mrio dataset cache " + std::to_string(kCacheVersion) + "\n" + simulated_by + "\nseed " +
                  std::to_string(seed) + "\n";
  k += file_line("scenario", fs::absolute(scenario_file).lexically_normal().string());
  k += file_line("scene", s.scene_file);
  std::vector<std::string> meshes;
  scene_files(YAML::LoadFile(s.scene_file), fs::path(s.scene_file).parent_path(), meshes);
  for (const auto& m : meshes) k += file_line("scene_file", m);
  k += file_line("radar_config", s.radar_config_file);
  return k;
}

std::string DatasetCache::entry(const std::string& key) const {
  return (fs::path(dir_) / hex64(fnv1a64(key))).string();
}

std::optional<Dataset> DatasetCache::load(const std::string& key) const {
  const std::string e = entry(key);
  const std::string key_file = (fs::path(e) / "key.txt").string();
  std::error_code ec;
  if (!fs::exists(key_file, ec)) return std::nullopt;
  try {
    if (read_text_file(key_file) != key) return std::nullopt;  // another key under the same hash
    return read_dataset(e);
  } catch (const Error& err) {
    std::fprintf(stderr, "warning: dataset cache entry %s does not read (%s); simulating again\n", e.c_str(),
                 err.what());
    return std::nullopt;
  }
}

void DatasetCache::store(const std::string& key, const Dataset& dataset) const {
  const std::string e = entry(key);
  std::error_code ec;
  if (fs::exists(e, ec)) return;
  static std::atomic<unsigned> counter{0};
  const std::string tmp = e + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
  try {
    fs::create_directories(dir_);
    write_dataset(tmp, dataset);
    write_text_file((fs::path(tmp) / "key.txt").string(), key);
    fs::rename(tmp, e, ec);  // fails if another writer got there first: theirs is the same dataset
    if (ec) fs::remove_all(tmp);
  } catch (const std::exception& err) {
    std::fprintf(stderr, "warning: cannot store a dataset in the cache %s (%s); going on without it\n", dir_.c_str(),
                 err.what());
    fs::remove_all(tmp, ec);
  }
}

}  // namespace mrio::sweep
