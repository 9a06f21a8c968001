#pragma once
/// The pipeline configuration's schema: every key spelled once (YAML section and key, unit, range, doc,
/// and the PipelineConfig member it sets). That table drives the YAML reader (read_pipeline_config), the
/// written config.yaml (pipeline_config_yaml), the sweep's parameter paths (which go through both) and the
/// generated reference docs/pipeline-config.md (pipeline_config_markdown).

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace mrio {

struct PipelineConfig;

enum class ConfigType { kBool, kInt, kDouble, kString, kChoice };

/// One key of the schema.
struct ConfigKey {
  std::string section;  ///< YAML section ("matcher")
  std::string key;      ///< key within it ("ndt_resolution_m")
  ConfigType type = ConfigType::kDouble;
  std::string unit;  ///< e.g. "m", "rad/s/sqrt(Hz)"; empty for none
  std::string doc;   ///< one line
  double min = -std::numeric_limits<double>::infinity();  ///< numbers: lower bound
  double max = std::numeric_limits<double>::infinity();   ///< numbers: upper bound
  bool min_open = false;                                  ///< the lower bound itself is excluded
  std::vector<std::string> choices;                       ///< kChoice: the names, in order
  /// The value as YAML scalar text (numbers in the shortest form that reads back bit-identical).
  std::function<std::string(const PipelineConfig&)> get;
  /// Member access for the reader, by type (only the one of `type` is set).
  std::function<bool&(PipelineConfig&)> ref_bool;
  std::function<int&(PipelineConfig&)> ref_int;
  std::function<double&(PipelineConfig&)> ref_double;
  std::function<std::string&(PipelineConfig&)> ref_string;
  std::function<void(PipelineConfig&, std::size_t)> set_choice;  ///< by index into choices

  std::string path() const { return section + "." + key; }
  /// "must be > 0", "must be in (0, 1]", ...; empty when the range is unbounded.
  std::string range_text() const;
};

/// The schema, in the order config.yaml is written.
const std::vector<ConfigKey>& pipeline_config_schema();
/// The sections, in order.
std::vector<std::string> pipeline_config_sections();
/// The reference page (Markdown): every section and key with its type, unit, range, default and doc.
std::string pipeline_config_markdown();

}  // namespace mrio
