#include "estimator/text_io.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "estimator/error.hpp"
#include "estimator/time.hpp"

namespace mrio {

std::string format_double(double value) {
  std::string out;
  append_double(out, value);
  return out;
}

void append_double(std::string& out, double value) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc()) throw Error("append_double: cannot format value");
  out.append(buf, end);
}

void append_int(std::string& out, std::int64_t value) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc()) throw Error("append_int: cannot format value");
  out.append(buf, end);
}

NumberError to_double(std::string_view text, double& out) {
  if (text.empty()) return NumberError::kEmpty;
  // from_chars does not take a leading '+'; accept it as writers of other tools emit it.
  const std::string_view digits = text.front() == '+' ? text.substr(1) : text;
  auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), out);
  if (ec == std::errc::result_out_of_range) return NumberError::kOutOfRange;
  if (ec != std::errc() || ptr != digits.data() + digits.size()) return NumberError::kNotANumber;
  return std::isfinite(out) ? NumberError::kNone : NumberError::kNonFinite;
}

NumberError to_int64(std::string_view text, std::int64_t& out) {
  if (text.empty()) return NumberError::kEmpty;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (ec == std::errc::result_out_of_range) return NumberError::kOutOfRange;
  if (ec != std::errc() || ptr != text.data() + text.size()) return NumberError::kNotANumber;
  return NumberError::kNone;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(sep, start);
    if (pos == std::string_view::npos) {
      out.push_back(line.substr(start));
      return out;
    }
    out.push_back(line.substr(start, pos - start));
    start = pos + 1;
  }
}

std::vector<std::string_view> split_whitespace(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

LineReader::LineReader(const std::string& path) : owned_(std::make_unique<std::ifstream>(path)), name_(path) {
  if (!*owned_) throw ParseError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  in_ = owned_.get();
}

LineReader::LineReader(std::istream& in, std::string name) : in_(&in), name_(std::move(name)) {}

bool LineReader::next(std::string& line) {
  if (!std::getline(*in_, line)) {
    if (in_->bad()) throw ParseError(name_, line_number_ + 1, "read error");
    return false;
  }
  ++line_number_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

void LineReader::fail(const std::string& what) const {
  throw ParseError(name_, line_number_, what);
}

double LineReader::parse_double(std::string_view field, std::string_view column) const {
  const std::string_view f = trim(field);
  const std::string col(column), text(f);
  double value = 0.0;
  switch (to_double(f, value)) {
    case NumberError::kNone: return value;
    case NumberError::kEmpty: fail("column '" + col + "': empty value");
    case NumberError::kOutOfRange: fail("column '" + col + "': value '" + text + "' out of range");
    case NumberError::kNonFinite: fail("column '" + col + "': non-finite value '" + text + "'");
    case NumberError::kNotANumber: break;
  }
  fail("column '" + col + "': '" + text + "' is not a number");
}

std::int64_t LineReader::parse_int(std::string_view field, std::string_view column) const {
  const std::string_view f = trim(field);
  const std::string col(column), text(f);
  std::int64_t value = 0;
  switch (to_int64(f, value)) {
    case NumberError::kNone: return value;
    case NumberError::kEmpty: fail("column '" + col + "': empty value");
    case NumberError::kOutOfRange: fail("column '" + col + "': integer '" + text + "' out of range");
    case NumberError::kNonFinite:
    case NumberError::kNotANumber: break;
  }
  fail("column '" + col + "': '" + text + "' is not an integer");
}

std::int64_t LineReader::parse_seconds_field(std::string_view field, std::string_view column) const {
  const std::string_view f = trim(field);
  const auto t = parse_seconds(f);
  if (!t) fail("column '" + std::string(column) + "': '" + std::string(f) + "' is not a finite time in seconds");
  return *t;
}

std::ofstream open_for_writing(const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot open for writing: " + std::strerror(errno));
  return out;
}

std::string read_text_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open for reading");
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_text_file(const std::string& path, std::string_view bytes) {
  auto out = open_for_writing(path);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) throw Error(path + ": write failed");
}

}  // namespace mrio
