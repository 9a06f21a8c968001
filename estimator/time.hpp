#pragma once
/// Time inside milli-rio: int64 nanoseconds. Seconds appear only at the edges (files, printing).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mrio {

/// A point in time or a duration, in nanoseconds.
using TimeNs = std::int64_t;

constexpr TimeNs kNsPerSecond = 1'000'000'000;

/// Seconds (double) to nanoseconds, rounded to the nearest nanosecond.
TimeNs seconds_to_ns(double seconds);

/// Nanoseconds to seconds (double; exact below 2^53 ns, about 104 days).
inline double ns_to_seconds(TimeNs t) {
  return static_cast<double>(t) * 1e-9;
}

/// Parses a decimal number of seconds ("1403636580.838555527", "-0.5", "12", "1.5e3") into nanoseconds.
/// Plain decimals are converted exactly (digits past the ninth decimal are rounded half away from zero);
/// exponent forms go through long double. Returns nullopt on anything that is not a finite number, and on
/// times beyond half of int64's range (|t| > 4.6e9 s, about 146 years from the epoch), so that the
/// difference of any two parsed times fits in a TimeNs.
std::optional<TimeNs> parse_seconds(std::string_view text);

/// Formats nanoseconds as decimal seconds with all nine decimals ("1403636580.838555527").
/// parse_seconds(format_seconds(t)) == t for every t parse_seconds accepts.
std::string format_seconds(TimeNs t);

/// For each time in `a`, the distance to the nearest time in the sorted `b` [s]; empty when b is empty.
/// (How far apart two streams are on one clock, e.g. a radar scan and the IMU sample paired with it.)
std::vector<double> nearest_time_gaps(const std::vector<TimeNs>& a, const std::vector<TimeNs>& sorted_b);

/// Median of a series (the upper median for an even count); 0 for an empty one.
double median_of(std::vector<double> values);

}  // namespace mrio
