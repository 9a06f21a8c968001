#include "estimator/time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <limits>

namespace mrio {

TimeNs seconds_to_ns(double seconds) {
  return static_cast<TimeNs>(std::llround(seconds * 1e9));
}

namespace {

std::optional<TimeNs> parse_with_exponent(std::string_view text) {
  std::string s(text);
  char* end = nullptr;
  const long double v = std::strtold(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  const long double ns = std::round(v * 1e9L);
  if (std::fabs(ns) > static_cast<long double>(std::numeric_limits<TimeNs>::max() / 2)) return std::nullopt;
  return static_cast<TimeNs>(ns);
}

}  // namespace

std::optional<TimeNs> parse_seconds(std::string_view text) {
  if (text.empty()) return std::nullopt;
  if (text.find_first_of("eE") != std::string_view::npos) return parse_with_exponent(text);
  std::size_t i = 0;
  bool negative = false;
  if (text[i] == '+' || text[i] == '-') {
    negative = text[i] == '-';
    ++i;
  }
  // Integer part: at most 10 digits keeps |seconds| * 1e9 inside int64 (about 292 years).
  std::int64_t whole = 0;
  std::size_t whole_digits = 0;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
    if (++whole_digits > 10) return std::nullopt;
    whole = whole * 10 + (text[i] - '0');
    ++i;
  }
  std::int64_t frac = 0;
  std::size_t frac_digits = 0;
  bool round_up = false;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
      if (frac_digits < 9) {
        frac = frac * 10 + (text[i] - '0');
      } else if (frac_digits == 9) {
        round_up = text[i] >= '5';
      }
      ++frac_digits;
      ++i;
    }
  }
  if (i != text.size() || (whole_digits == 0 && frac_digits == 0)) return std::nullopt;
  for (std::size_t k = std::min<std::size_t>(frac_digits, 9); k < 9; ++k) frac *= 10;
  std::int64_t ns = 0;
  if (__builtin_mul_overflow(whole, kNsPerSecond, &ns) || __builtin_add_overflow(ns, frac + (round_up ? 1 : 0), &ns))
    return std::nullopt;
  // Within half of int64's range (as the exponent form), so that the difference of any two stamps fits.
  if (ns > std::numeric_limits<TimeNs>::max() / 2) return std::nullopt;
  return negative ? -ns : ns;
}

std::string format_seconds(TimeNs t) {
  const bool negative = t < 0;
  // Work on the unsigned magnitude so that INT64_MIN does not overflow.
  const std::uint64_t mag = negative ? static_cast<std::uint64_t>(-(t + 1)) + 1 : static_cast<std::uint64_t>(t);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%llu.%09llu", negative ? "-" : "",
                static_cast<unsigned long long>(mag / kNsPerSecond),
                static_cast<unsigned long long>(mag % kNsPerSecond));
  return buf;
}

std::vector<double> nearest_time_gaps(const std::vector<TimeNs>& a, const std::vector<TimeNs>& b) {
  std::vector<double> out;
  if (b.empty()) return out;
  out.reserve(a.size());
  for (TimeNs t : a) {
    auto it = std::lower_bound(b.begin(), b.end(), t);
    TimeNs best = std::numeric_limits<TimeNs>::max();
    if (it != b.end()) best = *it - t;
    if (it != b.begin()) best = std::min(best, t - *std::prev(it));
    out.push_back(ns_to_seconds(best));
  }
  return out;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace mrio
