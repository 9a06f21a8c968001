#include "estimator/types.hpp"

namespace mrio {

std::string_view to_string(SourceKind kind) {
  switch (kind) {
    case SourceKind::kDirect: return "direct";
    case SourceKind::kMultipath: return "multipath";
    case SourceKind::kSidelobe: return "sidelobe";
    case SourceKind::kNoise: return "noise";
    case SourceKind::kNearField: return "near_field";
    case SourceKind::kActor: return "actor";
  }
  return "unknown";
}

std::optional<SourceKind> parse_source_kind(std::string_view name) {
  for (SourceKind k : {SourceKind::kDirect, SourceKind::kMultipath, SourceKind::kSidelobe, SourceKind::kNoise,
                       SourceKind::kNearField, SourceKind::kActor}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

}  // namespace mrio
