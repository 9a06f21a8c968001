#pragma once
/// Strict line-oriented text reading shared by the TUM, CSV and dataset readers: every failure names
/// the file, the line and what was wrong.

#include <cstdint>
#include <fstream>
#include <istream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mrio {

/// Shortest decimal text that reads back to exactly the same double (std::to_chars).
std::string format_double(double value);

/// Appends the shortest round-trip text of value to out, without temporaries (for bulk CSV writing).
void append_double(std::string& out, double value);
/// Appends a base-10 integer to out.
void append_int(std::string& out, std::int64_t value);

/// Why a text is not the number asked for.
enum class NumberError { kNone, kEmpty, kNotANumber, kOutOfRange, kNonFinite };
/// Parses the whole text (a leading '+' allowed) as a finite double.
NumberError to_double(std::string_view text, double& out);
/// Parses the whole text as a base-10 signed 64-bit integer.
NumberError to_int64(std::string_view text, std::int64_t& out);

/// Splits on a single separator character; empty fields are kept ("a,,b" -> 3 fields).
std::vector<std::string_view> split(std::string_view line, char sep);
/// Splits on runs of spaces and tabs; no empty fields.
std::vector<std::string_view> split_whitespace(std::string_view line);
/// Removes leading and trailing spaces, tabs and carriage returns.
std::string_view trim(std::string_view s);

/// The whole file as bytes; throws Error "path: cannot open for reading".
std::string read_text_file(const std::string& path);
/// Writes the bytes as the whole file (created or truncated); throws Error naming the path when it cannot
/// open or write it.
void write_text_file(const std::string& path, std::string_view bytes);

/// Reads a text file line by line, counting lines (1-based) and stripping a trailing '\r'.
class LineReader {
 public:
  /// Opens path; throws ParseError(path, 0, ...) if it cannot be opened.
  explicit LineReader(const std::string& path);
  /// Reads from a stream already open; name is used in messages.
  LineReader(std::istream& in, std::string name);

  /// Next line into `line`; false at end of file.
  bool next(std::string& line);
  std::int64_t line_number() const { return line_number_; }
  const std::string& name() const { return name_; }

  /// Throws ParseError at the current line.
  [[noreturn]] void fail(const std::string& what) const;

  /// Parses a finite double from a field; `column` names the field in the message.
  double parse_double(std::string_view field, std::string_view column) const;
  /// Parses a base-10 signed 64-bit integer.
  std::int64_t parse_int(std::string_view field, std::string_view column) const;
  /// Parses decimal seconds into nanoseconds (see parse_seconds).
  std::int64_t parse_seconds_field(std::string_view field, std::string_view column) const;

 private:
  std::unique_ptr<std::ifstream> owned_;
  std::istream* in_ = nullptr;
  std::string name_;
  std::int64_t line_number_ = 0;
};

/// Opens a file for writing; throws Error naming the path if it cannot.
std::ofstream open_for_writing(const std::string& path);

}  // namespace mrio
