#include "estimator/detail/yaml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio::detail {

namespace {

std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

[[noreturn]] void too_large(const std::string& name) {
  throw ParseError(name, 0, "larger than " + std::to_string(YamlReader::kMaxBytes >> 20) + " MiB");
}

// Walks the tree as a reader would (aliases followed, so "billion laughs" counts what it expands to) and
// refuses nesting or size beyond the limits before any reader recurses into it.
void check_shape(const YAML::Node& node, int depth, std::size_t& nodes, const std::string& name) {
  if (++nodes > YamlReader::kMaxNodes)
    throw ParseError(name, YamlReader::line_of(node),
                     "more than " + std::to_string(YamlReader::kMaxNodes) + " nodes (aliases expanding?)");
  if (!node.IsMap() && !node.IsSequence()) return;
  if (depth >= YamlReader::kMaxDepth)
    throw ParseError(name, YamlReader::line_of(node),
                     "nested deeper than " + std::to_string(YamlReader::kMaxDepth) + " levels");
  for (const auto& it : node) {
    if (node.IsMap()) {
      check_shape(it.first, depth + 1, nodes, name);
      check_shape(it.second, depth + 1, nodes, name);
    } else {
      check_shape(it, depth + 1, nodes, name);
    }
  }
}

YAML::Node load_or_throw(const std::string& text, const std::string& name) {
  if (text.size() > YamlReader::kMaxBytes) too_large(name);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParseError(name, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  std::size_t nodes = 0;
  check_shape(root, 0, nodes, name);
  return root;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size > static_cast<std::streamoff>(YamlReader::kMaxBytes)) too_large(path);  // before reading it
  in.seekg(0);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

YamlReader::YamlReader(const std::string& path) : name_(path), root_(load_or_throw(read_file(path), path)) {
  if (!root_.IsMap()) throw ParseError(path, line_of(root_), "expected a YAML mapping at the top level");
}

YamlReader::YamlReader(const std::string& text, const std::string& name)
    : name_(name), root_(load_or_throw(text, name)) {
  if (!root_.IsMap()) throw ParseError(name, line_of(root_), "expected a YAML mapping at the top level");
}

YAML::Node YamlReader::at(const YAML::Node& map, const std::string& key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return map[key];
}

int YamlReader::line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

void YamlReader::error(const YAML::Node& at, const std::string& key_path, const std::string& what) {
  errors_.push_back(format_location(name_, line_of(at), "'" + key_path + "': " + what));
}

YAML::Node YamlReader::child(const YAML::Node& map, const std::string& key, const std::string& path, bool required) {
  // A default-constructed YAML::Node counts as defined (a null); absence must be an Undefined node.
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node c = map[key];
  if (!c.IsDefined() || c.IsNull()) {
    if (required) error(map, join_path(path, key), "missing required key");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return c;
}

std::optional<double> YamlReader::as_double(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) {
    error(node, path, "expected a number");
    return std::nullopt;
  }
  const std::string& s = node.Scalar();
  double v = 0.0;
  const NumberError e = to_double(s, v);
  if (e == NumberError::kNone) return v;
  error(node, path, e == NumberError::kNonFinite ? "non-finite value '" + s + "'" : "'" + s + "' is not a number");
  return std::nullopt;
}

double YamlReader::get_double(const YAML::Node& map, const std::string& key, const std::string& path, double fallback,
                              bool required) {
  YAML::Node c = child(map, key, path, required);
  if (!c) return fallback;
  return as_double(c, join_path(path, key)).value_or(fallback);
}

long long YamlReader::get_int(const YAML::Node& map, const std::string& key, const std::string& path,
                              long long fallback, bool required) {
  YAML::Node c = child(map, key, path, required);
  if (!c) return fallback;
  const std::string full = join_path(path, key);
  if (!c.IsScalar()) {
    error(c, full, "expected an integer");
    return fallback;
  }
  const std::string& s = c.Scalar();
  std::int64_t v = 0;
  if (to_int64(s, v) != NumberError::kNone) {
    error(c, full, "'" + s + "' is not an integer");
    return fallback;
  }
  return v;
}

std::string YamlReader::get_string(const YAML::Node& map, const std::string& key, const std::string& path,
                                   const std::string& fallback, bool required) {
  YAML::Node c = child(map, key, path, required);
  if (!c) return fallback;
  if (!c.IsScalar()) {
    error(c, join_path(path, key), "expected a string");
    return fallback;
  }
  return c.Scalar();
}

bool YamlReader::get_bool(const YAML::Node& map, const std::string& key, const std::string& path, bool fallback,
                          bool required) {
  YAML::Node c = child(map, key, path, required);
  if (!c) return fallback;
  const std::string s = c.IsScalar() ? c.Scalar() : "";
  if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  error(c, join_path(path, key), "expected true or false");
  return fallback;
}

std::optional<Eigen::VectorXd> YamlReader::get_vector(const YAML::Node& map, const std::string& key,
                                                      const std::string& path, int n, bool required) {
  YAML::Node c = child(map, key, path, required);
  if (!c) return std::nullopt;
  const std::string full = join_path(path, key);
  if (!c.IsSequence() || static_cast<int>(c.size()) != n) {
    error(c, full, "expected a sequence of " + std::to_string(n) + " numbers");
    return std::nullopt;
  }
  Eigen::VectorXd v(n);
  bool good = true;
  for (int i = 0; i < n; ++i) {
    auto d = as_double(c[i], full + "[" + std::to_string(i) + "]");
    if (!d) good = false;
    v[i] = d.value_or(0.0);
  }
  if (!good) return std::nullopt;
  return v;
}

Eigen::Isometry3d YamlReader::get_pose(const YAML::Node& map, const std::string& key, const std::string& path,
                                       bool required) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  YAML::Node c = child(map, key, path, required);
  if (!c) return T;
  const std::string full = join_path(path, key);
  if (c.IsSequence()) return matrix_pose(c, full);
  if (!c.IsMap()) {
    error(c, full, "expected a 4x4 matrix or a mapping with 'translation' and 'rotation_xyzw'");
    return T;
  }
  check_keys(c, full, {"translation", "rotation_xyzw"});
  if (auto t = get_vector(c, "translation", full, 3, true)) T.translation() = *t;
  if (auto q = get_vector(c, "rotation_xyzw", full, 4, true)) {
    Eigen::Quaterniond quat((*q)[3], (*q)[0], (*q)[1], (*q)[2]);
    const double norm = quat.norm();
    if (std::fabs(norm - 1.0) > 1e-3) {
      error(c["rotation_xyzw"], full + ".rotation_xyzw", "quaternion norm " + format_double(norm) + " is not 1");
    } else {
      T.linear() = quat.normalized().toRotationMatrix();
    }
  }
  return T;
}

Eigen::Isometry3d YamlReader::matrix_pose(const YAML::Node& c, const std::string& full) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (c.size() != 4) {
    error(c, full, "expected 4 rows of 4 numbers (a homogeneous transform)");
    return T;
  }
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    const YAML::Node row = c[r];
    if (!row.IsSequence() || row.size() != 4) {
      error(row, full, "row " + std::to_string(r) + " is not a sequence of 4 numbers");
      return T;
    }
    for (int k = 0; k < 4; ++k) {
      auto v = as_double(row[k], full + "[" + std::to_string(r) + "][" + std::to_string(k) + "]");
      if (!v) return T;
      M(r, k) = *v;
    }
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0.0 ||
      (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 0.0) {
    error(c, full, "not a rigid transform (rotation block must be orthonormal with det +1, last row 0 0 0 1)");
    return T;
  }
  T.linear() = R;
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

std::optional<std::string> YamlReader::key_name(const YAML::Node& key, const std::string& path) {
  if (key.IsScalar()) return key.Scalar();
  error(key, path.empty() ? "(key)" : path, "a key must be a plain name, not a list or a mapping");
  return std::nullopt;
}

void YamlReader::check_keys(const YAML::Node& map, const std::string& path, const std::set<std::string>& known) {
  if (!map.IsDefined() || map.IsNull()) return;
  if (!map.IsMap()) {
    // A section given as a list or a value would otherwise pass with every key at its default.
    error(map, path.empty() ? "(top level)" : path, "expected a mapping of keys");
    return;
  }
  for (const auto& kv : map) {
    const auto key = key_name(kv.first, path);
    if (!key) continue;
    const std::string& k = *key;
    if (!known.count(k)) {
      std::string list;
      for (const auto& name : known) list += (list.empty() ? "" : ", ") + name;
      error(kv.first, join_path(path, k), "unknown key (known here: " + list + ")");
    }
  }
}

void YamlReader::finish() const {
  if (errors_.empty()) return;
  std::string msg;
  for (const auto& e : errors_) msg += (msg.empty() ? "" : "\n") + e;
  throw Error(msg);
}

void emit_pose(YAML::Emitter& out, const Eigen::Isometry3d& T) {
  // The full matrix, written in shortest round-trip form, reads back bit-identical.
  const Eigen::Matrix4d M = T.matrix();
  out << YAML::BeginSeq;
  for (int r = 0; r < 4; ++r) {
    out << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < 4; ++k) out << format_double(M(r, k));
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

}  // namespace mrio::detail
