// PCD header and length checks, before PCL's reader sees the bytes (it trusts the header:
// a wrong SIZE, a short body or an absurd POINTS reads past the buffer or exhausts memory).
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <vector>

#include "intentguide/core/error.hpp"
#include "intentguide/perception/cloud.hpp"

namespace intentguide::perception {
namespace {

constexpr std::size_t kMaxPoints = 50'000'000;

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

bool toUnsigned(const std::string& s, std::size_t& v) {
  const auto* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  return r.ec == std::errc() && r.ptr == end;
}

bool isNumber(const std::string& s) {
  if (s == "nan" || s == "NaN" || s == "-nan" || s == "inf" || s == "-inf") return true;
  char* end = nullptr;
  (void)std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && !s.empty();
}

}  // namespace

std::size_t validatePcd(const std::string& bytes, const std::string& source) {
  std::map<std::string, std::vector<std::string>> header;
  std::map<std::string, std::size_t> line_of;
  std::size_t pos = 0, line_no = 0, data_start = std::string::npos;
  while (pos < bytes.size()) {
    const std::size_t eol = bytes.find('\n', pos);
    std::string line = bytes.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    pos = eol == std::string::npos ? bytes.size() : eol + 1;
    ++line_no;
    if (line.empty()) continue;
    // PCL 1.13's reader dereferences null on a header line of only whitespace (found by fuzz_pcd).
    if (line.find_first_not_of(" \t\r\v\f") == std::string::npos)
      throw InputError(source, line_no, "", "a header line holds only whitespace (remove it)");
    if (line.back() == '\r') line.pop_back();
    if (line[0] == '#') continue;
    if (std::any_of(line.begin(), line.end(), [](char ch) { return (ch < 32 || ch > 126) && ch != '\t'; }))
      throw InputError(source, line_no, "", "a header line holds a control or non-ASCII byte (is this a PCD file?)");
    auto t = tokens(line);
    static const char* known[] = {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return t[0] == k; }) == std::end(known))
      throw InputError(source, line_no, t[0], "not a PCD header keyword (is this a PCD file?)", "field");
    const std::string key = t[0];
    if (header.count(key)) throw InputError(source, line_no, key, "appears twice in the header", "field");
    t.erase(t.begin());
    header[key] = t;
    line_of[key] = line_no;
    if (key == "DATA") {
      data_start = pos;
      break;
    }
  }
  // PCL 1.13's reader does not stop at DATA: it goes on reading lines as header until one does
  // not start with a keyword prefix or '#' (empty lines skipped), so a binary body that begins
  // like a header line re-defines the cloud after these checks (fuzz_pcd: a corrupted heap).
  for (std::size_t p = data_start, body_line = line_no; data_start != std::string::npos && p < bytes.size();) {
    const std::size_t eol = bytes.find('\n', p);
    const std::string line = bytes.substr(p, eol == std::string::npos ? std::string::npos : eol - p);
    p = eol == std::string::npos ? bytes.size() : eol + 1;
    ++body_line;
    if (line.empty()) continue;
    const std::size_t first = line.find_first_not_of(" \t\r\v\f");
    if (first == std::string::npos)
      throw InputError(source, body_line, "DATA",
                       "the data begins with a line of only whitespace, which PCL reads as a header line", "field");
    static const char* prefixes[] = {"#",     "VERSION", "FIELDS", "COLUMNS",   "SIZE",   "TYPE",
                                     "COUNT", "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    for (const char* k : prefixes)
      if (line.compare(first, std::strlen(k), k) == 0)
        throw InputError(source, body_line, "DATA",
                         fmt::format("the data begins like a header line ('{}'), which PCL's reader would parse as one", k),
                         "field");
    break;
  }
  auto need = [&](const char* key) -> const std::vector<std::string>& {
    auto it = header.find(key);
    if (it == header.end()) throw InputError(source, line_no, key, "missing from the header (not a PCD file?)", "field");
    return it->second;
  };
  const auto& fields = need("FIELDS");
  const auto& sizes = need("SIZE");
  const auto& types = need("TYPE");
  const auto& data = need("DATA");
  std::vector<std::string> counts = header.count("COUNT") ? header["COUNT"] : std::vector<std::string>(fields.size(), "1");
  if (fields.empty()) throw InputError(source, line_of["FIELDS"], "FIELDS", "no fields", "field");
  for (const char* k : {"SIZE", "TYPE", "COUNT"}) {
    const std::size_t n = std::string(k) == "SIZE" ? sizes.size() : std::string(k) == "TYPE" ? types.size() : counts.size();
    if (n != fields.size())
      throw InputError(source, line_of.count(k) ? line_of[k] : line_of["FIELDS"], k,
                       fmt::format("has {} entries for {} fields", n, fields.size()), "field");
  }
  std::size_t point_bytes = 0, values_per_point = 0;
  bool x = false, y = false, z = false;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    std::size_t size = 0, count = 0;
    if (!toUnsigned(sizes[i], size) || (size != 1 && size != 2 && size != 4 && size != 8))
      throw InputError(source, line_of["SIZE"], fields[i], "SIZE must be 1, 2, 4 or 8, found '" + sizes[i] + "'", "field");
    if (types[i] != "F" && types[i] != "I" && types[i] != "U")
      throw InputError(source, line_of["TYPE"], fields[i], "TYPE must be F, I or U, found '" + types[i] + "'", "field");
    if (types[i] == "F" && size != 4 && size != 8)
      throw InputError(source, line_of["TYPE"], fields[i], "a float field must have SIZE 4 or 8", "field");
    if (!toUnsigned(counts[i], count) || count == 0 || count > 4096)
      throw InputError(source, line_of.count("COUNT") ? line_of["COUNT"] : line_of["FIELDS"], fields[i],
                       "COUNT must be a whole number in [1, 4096], found '" + counts[i] + "'", "field");
    if (fields[i] == "x" || fields[i] == "y" || fields[i] == "z") {
      if (types[i] != "F" || size != 4 || count != 1)
        throw InputError(source, line_of["TYPE"], fields[i], "x, y, z must be single 4-byte floats (TYPE F, SIZE 4, COUNT 1)",
                         "field");
      (fields[i] == "x" ? x : fields[i] == "y" ? y : z) = true;
    }
    point_bytes += size * count;
    values_per_point += count;
  }
  if (!x || !y || !z) throw InputError(source, line_of["FIELDS"], "FIELDS", "needs x, y and z fields", "field");
  std::size_t width = 0, height = 1, points = 0;
  if (need("WIDTH").size() != 1 || !toUnsigned(header["WIDTH"][0], width) || width == 0)
    throw InputError(source, line_of["WIDTH"], "WIDTH", "expected a positive whole number", "field");
  if (header.count("HEIGHT") && (header["HEIGHT"].size() != 1 || !toUnsigned(header["HEIGHT"][0], height) || height == 0))
    throw InputError(source, line_of["HEIGHT"], "HEIGHT", "expected a positive whole number", "field");
  if (width > kMaxPoints || height > kMaxPoints || width * height > kMaxPoints)
    throw InputError(source, line_of["WIDTH"], "WIDTH", fmt::format("more than {} points", kMaxPoints), "field");
  points = width * height;
  if (header.count("POINTS")) {
    std::size_t p = 0;
    if (header["POINTS"].size() != 1 || !toUnsigned(header["POINTS"][0], p) || p != points)
      throw InputError(source, line_of["POINTS"], "POINTS", fmt::format("must equal WIDTH x HEIGHT = {}", points), "field");
  }
  if (header.count("VIEWPOINT")) {
    const auto& v = header["VIEWPOINT"];
    if (v.size() != 7 || !std::all_of(v.begin(), v.end(), isNumber))
      throw InputError(source, line_of["VIEWPOINT"], "VIEWPOINT", "expected 7 numbers (tx ty tz qw qx qy qz)", "field");
  }
  if (data.size() != 1) throw InputError(source, line_of["DATA"], "DATA", "expected ascii, binary or binary_compressed", "field");
  const std::size_t body = data_start == std::string::npos ? 0 : bytes.size() - data_start;
  if (data[0] == "binary") {
    if (body < points * point_bytes)
      throw InputError(source, line_of["DATA"], "DATA",
                       fmt::format("binary body holds {} bytes, {} points need {}", body, points, points * point_bytes), "field");
  } else if (data[0] == "binary_compressed") {
    if (body < 8) throw InputError(source, line_of["DATA"], "DATA", "binary_compressed body is missing its sizes", "field");
    std::uint32_t compressed = 0, uncompressed = 0;
    std::memcpy(&compressed, bytes.data() + data_start, 4);
    std::memcpy(&uncompressed, bytes.data() + data_start + 4, 4);
    if (uncompressed != points * point_bytes)
      throw InputError(source, line_of["DATA"], "DATA",
                       fmt::format("binary_compressed holds {} bytes uncompressed, {} points need {}", uncompressed, points,
                                   points * point_bytes),
                       "field");
    if (body - 8 < compressed)
      throw InputError(source, line_of["DATA"], "DATA",
                       fmt::format("binary_compressed body is truncated ({} of {} bytes)", body - 8, compressed), "field");
  } else if (data[0] == "ascii") {
    std::size_t rows = 0, p = data_start == std::string::npos ? bytes.size() : data_start, row_line = line_no;
    while (p < bytes.size() && rows < points) {
      const std::size_t eol = bytes.find('\n', p);
      const std::string line = bytes.substr(p, eol == std::string::npos ? std::string::npos : eol - p);
      p = eol == std::string::npos ? bytes.size() : eol + 1;
      ++row_line;
      const auto t = tokens(line);
      if (t.empty()) continue;
      if (t.size() != values_per_point)
        throw InputError(source, row_line, "", fmt::format("{} values, the header promises {}", t.size(), values_per_point));
      for (std::size_t i = 0; i < t.size(); ++i)
        if (!isNumber(t[i])) throw InputError(source, row_line, "", fmt::format("value {} '{}' is not a number", i + 1, t[i]));
      ++rows;
    }
    if (rows < points)
      throw InputError(source, row_line, "", fmt::format("ascii body has {} points, the header promises {}", rows, points));
  } else {
    throw InputError(source, line_of["DATA"], "DATA", "expected ascii, binary or binary_compressed, found '" + data[0] + "'",
                     "field");
  }
  return points;
}

}  // namespace intentguide::perception
