#pragma once
/// Exception types of milli-rio. Libraries never exit: bad input throws one of these.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace mrio {

/// Base class of every error milli-rio throws on bad input or bad configuration.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An error located in a text file: the message reads "file:line: what".
class ParseError : public Error {
 public:
  /// @param file path as the user gave it; @param line 1-based line number, 0 when the file as a whole is wrong.
  ParseError(const std::string& file, std::int64_t line, const std::string& what);

  const std::string& file() const { return file_; }
  std::int64_t line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::int64_t line_;
  std::string reason_;
};

/// Formats "file:line: what" (or "file: what" when line is 0).
std::string format_location(const std::string& file, std::int64_t line, const std::string& what);

}  // namespace mrio
