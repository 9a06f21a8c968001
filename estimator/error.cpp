#include "estimator/error.hpp"

namespace mrio {

std::string format_location(const std::string& file, std::int64_t line, const std::string& what) {
  // Built with append rather than operator+ chains: GCC 12 warns falsely (-Wrestrict) on the latter.
  std::string out;
  out.reserve(file.size() + what.size() + 24);
  out.append(file);
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ").append(what);
  return out;
}

ParseError::ParseError(const std::string& file, std::int64_t line, const std::string& what)
    : Error(format_location(file, line, what)), file_(file), line_(line), reason_(what) {}

}  // namespace mrio
