#pragma once
/// Private helper for the YAML readers of milli-rio (include from .cpp files only: it pulls in yaml-cpp).
/// It collects every missing, ill-typed or unknown key of a file and fails once, naming file, line and key.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mrio::detail {

class YamlReader {
 public:
  /// Limits on hostile input (docs/reliability.md): no configuration file of ours comes near them.
  static constexpr std::size_t kMaxBytes = 16u << 20;     ///< file size
  static constexpr int kMaxDepth = 32;                    ///< nesting of maps and sequences
  static constexpr std::size_t kMaxNodes = 1'000'000;     ///< nodes, counting each use of an alias

  /// Loads and parses `path`; a YAML syntax error, or input beyond the limits, throws ParseError.
  explicit YamlReader(const std::string& path);
  /// Parses YAML text held in memory; `name` stands for the file in messages.
  YamlReader(const std::string& text, const std::string& name);

  const YAML::Node& root() const { return root_; }
  const std::string& name() const { return name_; }

  /// map[key] when `map` is a mapping, else an Undefined node. yaml-cpp's operator[] throws its own
  /// BadSubscript on a scalar and InvalidNode on an iterator's pair: readers index through this instead.
  static YAML::Node at(const YAML::Node& map, const std::string& key);

  /// 1-based line of a node (0 if unknown).
  static int line_of(const YAML::Node& node);

  /// Records an error at a node.
  void error(const YAML::Node& at, const std::string& key_path, const std::string& what);

  /// Child `key` of map `map`, or a null node (and an error when required).
  YAML::Node child(const YAML::Node& map, const std::string& key, const std::string& path, bool required);

  /// Typed getters: record an error and return the fallback when missing (if required) or ill-typed.
  double get_double(const YAML::Node& map, const std::string& key, const std::string& path, double fallback,
                    bool required = false);
  long long get_int(const YAML::Node& map, const std::string& key, const std::string& path, long long fallback,
                    bool required = false);
  std::string get_string(const YAML::Node& map, const std::string& key, const std::string& path,
                         const std::string& fallback, bool required = false);
  bool get_bool(const YAML::Node& map, const std::string& key, const std::string& path, bool fallback,
                bool required = false);
  /// A sequence of exactly n finite numbers.
  std::optional<Eigen::VectorXd> get_vector(const YAML::Node& map, const std::string& key, const std::string& path,
                                            int n, bool required = false);
  /// A rigid transform written either as a 4x4 homogeneous matrix (list of rows) or as
  /// {translation: [x, y, z], rotation_xyzw: [qx, qy, qz, qw]}.
  Eigen::Isometry3d get_pose(const YAML::Node& map, const std::string& key, const std::string& path,
                             bool required = false);

  /// Parses a scalar node as a finite double, recording an error otherwise.
  std::optional<double> as_double(const YAML::Node& node, const std::string& path);

  /// The name of a mapping key, or nullopt (and an error) when the key is not a plain scalar (`? [a, b]`).
  std::optional<std::string> key_name(const YAML::Node& key, const std::string& path);

  /// Records an error for each key of `map` not in `known`.
  void check_keys(const YAML::Node& map, const std::string& path, const std::set<std::string>& known);

  /// Throws Error listing all recorded errors ("file:line: key: what", one per line) if there are any.
  void finish() const;
  bool ok() const { return errors_.empty(); }

 private:
  Eigen::Isometry3d matrix_pose(const YAML::Node& rows, const std::string& path);

  std::string name_;
  YAML::Node root_;
  std::vector<std::string> errors_;
};

/// Writes a rigid transform as a 4x4 matrix (the exact form get_pose() reads back bit-identical).
void emit_pose(YAML::Emitter& out, const Eigen::Isometry3d& T);

}  // namespace mrio::detail
