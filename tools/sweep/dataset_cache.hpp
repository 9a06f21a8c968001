#pragma once
/// Simulated datasets kept on disk between sweeps, shards and resumes, content-addressed: the key is the
/// text of everything that decides the simulation's bytes (the program build, the seed, and the bytes of
/// the scenario YAML, its scene YAML, every file the scene names, and the radar .cfg). An entry is
/// DIR/<fnv1a-64 of the key>/ holding the dataset folder (`mrio check` reads it) and key.txt; a lookup
/// compares the whole key, so a hash collision is a miss, never another scenario's data. Writers build an
/// entry in a private temporary folder and rename it into place: concurrent shards on a shared file system
/// never see half an entry, and the first to finish wins.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "estimator/dataset.hpp"

namespace mrio::sweep {

/// 64-bit FNV-1a of `bytes`.
std::uint64_t fnv1a64(std::string_view bytes);

/// This program's identity: its GNU build id (what the linker hashes the binary into), else a hash of its
/// file. A rebuilt simulator is another program, so its datasets are other entries.
std::string program_id();

class DatasetCache {
 public:
  /// `dir` is created on first store.
  explicit DatasetCache(std::string dir);
  /// The key of `scenario_file` simulated with `seed` (reads the files it names). `simulated_by` is its line
  /// naming what simulates: this program, unless a caller that shares entries between programs names the
  /// simulator's build another way.
  static std::string key(const std::string& scenario_file, std::uint64_t seed,
                         const std::string& simulated_by = "program " + program_id());
  /// The entry's folder for a key.
  std::string entry(const std::string& key) const;
  /// The dataset stored under `key`, or nullopt (no entry, another key under that hash, or an entry that
  /// does not read: a warning on stderr names it, and the caller simulates again).
  std::optional<Dataset> load(const std::string& key) const;
  /// Stores `dataset` under `key` unless an entry is there already. A failure to write (a full disk, a
  /// read-only cache) is a warning, not an error: the sweep goes on without the cache.
  void store(const std::string& key, const Dataset& dataset) const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

}  // namespace mrio::sweep
