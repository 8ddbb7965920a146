#pragma once
// Load-time errors: every message names the file, line, column/key and what was expected.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace intentguide {

/// Thrown when user input (a trial file, a config, a command-line value) is malformed.
/// `what()` reads "FILE:LINE: column 'COL': MESSAGE" with the parts that are known
/// (`label` is "column" for tables, "key" for configs, "option" or "command" for the command
/// line; without a file, FILE reads "command line" for those, else "<input>").
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::size_t line, std::string column, const std::string& message,
             const std::string& label = "column");

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  /// 1-based line number, 0 when the error concerns the whole file.
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  /// Column or key name, empty when not applicable.
  [[nodiscard]] const std::string& column() const noexcept { return column_; }
  /// The message without the "FILE:LINE: label 'COL': " prefix.
  [[nodiscard]] const std::string& message() const noexcept { return message_; }
  /// "column", "key", "option", ...
  [[nodiscard]] const std::string& label() const noexcept { return label_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string column_;
  std::string message_;
  std::string label_;
};

}  // namespace intentguide
