#pragma once
// Whole-file reads and atomic writes with errors that name the file.
#include <string>

namespace intentguide {

/// Reads a whole file (binary); throws InputError naming it when it cannot be read.
[[nodiscard]] std::string readWholeFile(const std::string& path);

/// Writes `bytes` to a temporary file beside `path`, then renames it into place, so a reader
/// never sees half a file. Refuses (InputError) to replace an existing file unless `overwrite`.
void writeFileAtomically(const std::string& path, const std::string& bytes, bool overwrite);

}  // namespace intentguide
