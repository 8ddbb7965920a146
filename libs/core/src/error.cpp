#include "intentguide/core/error.hpp"

#include <fmt/format.h>

#include <utility>

namespace intentguide {
namespace {
std::string compose(const std::string& file, std::size_t line, const std::string& column, const std::string& message,
                    const std::string& label) {
  // No file: a command-line option or command, or an input without a name.
  const bool command_line = label == "option" || label == "command";
  const std::string where = !file.empty() ? file : command_line ? std::string("command line") : std::string("<input>");
  return fmt::format("{}{}: {}{}", where, line > 0 ? fmt::format(":{}", line) : "",
                     column.empty() ? std::string() : fmt::format("{} '{}': ", label, column), message);
}
}  // namespace

InputError::InputError(std::string file, std::size_t line, std::string column, const std::string& message,
                       const std::string& label)
    : std::runtime_error(compose(file, line, column, message, label)),
      file_(std::move(file)),
      line_(line),
      column_(std::move(column)),
      message_(message),
      label_(label) {}

}  // namespace intentguide
