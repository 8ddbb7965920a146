#include "intentguide/core/file_io.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "intentguide/core/error.hpp"

namespace intentguide {

std::size_t regularFileSize(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) throw InputError(path, 0, "", "cannot open: no such file");
  if (fs::is_directory(status)) throw InputError(path, 0, "", "is a directory, expected a file");
  if (!fs::is_regular_file(status)) throw InputError(path, 0, "", "is not a regular file (a device or a pipe?), expected a file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw InputError(path, 0, "", "cannot read the file's size: " + ec.message());
  return static_cast<std::size_t>(size);
}

std::string readWholeFile(const std::string& path, std::size_t max_bytes) {
  const std::size_t size = regularFileSize(path);
  if (size > max_bytes)
    throw InputError(path, 0, "",
                     fmt::format("is {:.1f} MiB, more than the {:.0f} MiB this reader accepts",
                                 static_cast<double>(size) / (1 << 20), static_cast<double>(max_bytes) / (1 << 20)));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size))
    throw InputError(path, 0, "", "read failed (the file shrank while read?)");
  return bytes;
}

void writeFileAtomically(const std::string& path, const std::string& bytes, bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, 0, "", "is a directory, not a file");
  if (!overwrite && fs::exists(path, ec)) throw InputError(path, 0, "", "file exists; refusing to overwrite it (use --force)");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(path, 0, "", fmt::format("cannot create file: no directory '{}'", parent.string()));
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, 0, "", "cannot create file (permissions?)");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw InputError(path, 0, "", "write failed");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();  // (remove() below resets ec)
    fs::remove(tmp, ec);
    throw InputError(path, 0, "", "cannot move the temporary file into place: " + why);
  }
}

}  // namespace intentguide
