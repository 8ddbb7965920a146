#pragma once
// Whole-file reads and atomic writes with errors that name the file.
#include <cstddef>
#include <string>

namespace intentguide {

/// Bytes a whole-file read accepts unless told otherwise (2 GiB).
inline constexpr std::size_t kMaxFileBytes = std::size_t{2} << 30;
/// Bytes a YAML configuration (session, perception, ROS 2 parameters) may have (16 MiB).
inline constexpr std::size_t kMaxConfigBytes = std::size_t{16} << 20;

/// The size in bytes of a regular file. Throws InputError naming it when it is missing, a
/// directory or not a regular file (a device such as /dev/zero or a pipe, which could be read
/// forever): for readers that stream a file too large to hold (ROS 1 bags).
[[nodiscard]] std::size_t regularFileSize(const std::string& path);

/// Reads a whole regular file (binary). Throws InputError naming it when it is missing, a
/// directory, not a regular file (a device such as /dev/zero or a pipe, which could be read
/// forever), larger than `max_bytes`, or unreadable: memory and time stay bounded by the size.
[[nodiscard]] std::string readWholeFile(const std::string& path, std::size_t max_bytes = kMaxFileBytes);

/// Writes `bytes` to a temporary file beside `path`, then renames it into place, so a reader
/// never sees half a file. Refuses (InputError) to replace an existing file unless `overwrite`.
void writeFileAtomically(const std::string& path, const std::string& bytes, bool overwrite);

}  // namespace intentguide
