#include "intentguide/core/trial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"

namespace intentguide {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return out;
    }
    out.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

// Printable excerpt of a bad field for messages (bounded, no control characters).
std::string excerpt(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 32)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 32) out += "...";
  return out;
}

struct Columns {
  std::size_t count{0};
  std::size_t t{0}, goal{0};
  std::size_t ee[3]{};
  std::size_t q[4]{};
  bool has_q{false};
  std::vector<std::size_t> obj;  // 3 per object
  std::vector<std::string> names;
};

Columns parseHeader(std::string_view line, const std::string& source, std::size_t lineno) {
  Columns c;
  std::map<std::string, std::size_t, std::less<>> index;
  for (auto field : splitFields(line)) {
    std::string name(field);
    if (name.empty()) throw InputError(source, lineno, fmt::format("#{}", c.names.size() + 1), "empty column name in header");
    if (!index.emplace(name, c.names.size()).second) throw InputError(source, lineno, name, "duplicate column in header");
    c.names.push_back(name);
  }
  c.count = c.names.size();
  auto need = [&](const std::string& name) {
    auto it = index.find(name);
    if (it == index.end()) throw InputError(source, lineno, name, "missing required column in header");
    return it->second;
  };
  c.t = need("t");
  c.ee[0] = need("ee_x");
  c.ee[1] = need("ee_y");
  c.ee[2] = need("ee_z");
  c.goal = need("goal");
  static const char* qn[4] = {"ee_qx", "ee_qy", "ee_qz", "ee_qw"};
  int present = 0;
  for (const char* n : qn) present += index.count(std::string_view(n)) ? 1 : 0;
  if (present != 0 && present != 4) {
    for (const char* n : qn)
      if (!index.count(std::string_view(n)))
        throw InputError(source, lineno, n, "orientation columns must be all four of ee_qx, ee_qy, ee_qz, ee_qw or none");
  }
  c.has_q = present == 4;
  if (c.has_q)
    for (int i = 0; i < 4; ++i) c.q[i] = index.find(std::string_view(qn[i]))->second;
  for (int k = 0;; ++k) {
    const std::string px = fmt::format("obj{}_x", k);
    const bool any = index.count(px) || index.count(fmt::format("obj{}_y", k)) || index.count(fmt::format("obj{}_z", k));
    if (!any) break;
    for (const char* axis : {"x", "y", "z"}) c.obj.push_back(need(fmt::format("obj{}_{}", k, axis)));
  }
  if (c.obj.empty()) throw InputError(source, lineno, "obj0_x", "no objects: a trial needs obj0_x, obj0_y, obj0_z at least");
  // An object column after a gap (obj0, obj2 without obj1) is a mistake, not an extra column.
  const std::size_t k_count = c.obj.size() / 3;
  for (const auto& [name, idx] : index) {
    int k = -1;
    char axis = 0;
    if (std::sscanf(name.c_str(), "obj%d_%c", &k, &axis) == 2 && k >= 0 && static_cast<std::size_t>(k) >= k_count &&
        name == fmt::format("obj{}_{}", k, axis))
      throw InputError(source, lineno, name,
                       fmt::format("object columns must be numbered from 0 without gaps (obj{} missing)", k_count));
  }
  return c;
}

double parseNumber(std::string_view field, const std::string& source, std::size_t lineno, const std::string& column) {
  double v = 0.0;
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (first != last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (field.empty() || ec != std::errc() || ptr != last) {
    if (ec == std::errc::result_out_of_range)
      throw InputError(source, lineno, column, fmt::format("number out of range ('{}')", excerpt(field)));
    throw InputError(source, lineno, column, fmt::format("not a number ('{}')", excerpt(field)));
  }
  if (!std::isfinite(v))
    throw InputError(source, lineno, column, fmt::format("value must be finite, found '{}'", excerpt(field)));
  return v;
}

}  // namespace

std::optional<std::string> Trial::meta(std::string_view key) const {
  for (const auto& [k, v] : metadata)
    if (k == key) return v;
  return std::nullopt;
}

void Trial::setMeta(const std::string& key, const std::string& value) {
  for (auto& [k, v] : metadata)
    if (k == key) {
      v = value;
      return;
    }
  metadata.emplace_back(key, value);
}

void offsetInToolFrame(Trial& trial, const Eigen::Vector3d& offset_m, const std::string& option) {
  if (!offset_m.allFinite()) throw InputError("", 0, option, "not a finite number", "option");
  if (offset_m.isZero(0.0)) return;
  if (!trial.has_orientation)
    throw InputError(trial.source, 0, option, "needs the EE orientation (ee_qx..ee_qw columns); this trial has none", "option");
  for (std::size_t i = 0; i < trial.rows(); ++i) trial.ee_position[i] += trial.ee_orientation[i] * offset_m;
}

void offsetAlongToolAxis(Trial& trial, double offset_m, const std::string& option) {
  offsetInToolFrame(trial, Eigen::Vector3d(0.0, 0.0, offset_m), option);
}

double medianNearestObjectDistance(const Trial& trial) {
  std::vector<double> d;
  d.reserve(trial.rows());
  for (std::size_t i = 0; i < trial.rows(); ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < trial.num_objects; ++k) nearest = std::min(nearest, (trial.object(i, k) - trial.ee_position[i]).norm());
    if (std::isfinite(nearest)) d.push_back(nearest);
  }
  if (d.empty()) return 0.0;
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

std::string positionUnitsWarning(const Trial& trial) {
  const double d = medianNearestObjectDistance(trial);
  if (!(d > kMaxPlausibleReach)) return {};
  return fmt::format(
      "{}: the EE is a median {:.4g} from its nearest object, as no tabletop scene in metres is: positions in millimetres "
      "or centimetres? Trial files are in metres; evaluate and plot rescale with --position-scale 0.001 (mm) or 0.01 (cm)",
      trial.source, d);
}

void scalePositions(Trial& trial, double factor, const std::string& option) {
  if (!std::isfinite(factor) || !(factor > 0.0))
    throw InputError("", 0, option, fmt::format("must be a finite number above 0, found {}", factor), "option");
  if (factor == 1.0) return;
  for (auto& p : trial.ee_position) p *= factor;
  for (auto& p : trial.object_position) p *= factor;
}

void Trial::checkConsistent() const {
  const std::size_t n = rows();
  const auto k = static_cast<std::size_t>(num_objects);
  if (ee_position.size() != n || goal.size() != n || object_position.size() != n * k ||
      (has_orientation && ee_orientation.size() != n) || (!has_orientation && !ee_orientation.empty()) ||
      extra.size() != n * extra_names.size())
    throw std::logic_error("Trial: per-row vectors disagree in length");
}

Trial parseTrialCsv(std::string_view text, const std::string& source) {
  Trial trial;
  trial.source = source;
  std::optional<Columns> cols;
  std::size_t lineno = 0;
  // A UTF-8 byte-order mark (spreadsheet exports write one) is not part of the first line.
  std::size_t pos = text.starts_with("\xEF\xBB\xBF") ? 3 : 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++lineno;
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    if (line.front() == '#') {
      std::string_view body = trim(line.substr(1));
      const std::size_t colon = body.find(':');
      if (colon != std::string_view::npos && colon > 0)
        trial.metadata.emplace_back(std::string(trim(body.substr(0, colon))), std::string(trim(body.substr(colon + 1))));
      continue;
    }
    if (line.find('\0') != std::string_view::npos)
      throw InputError(source, lineno, "", "binary data (NUL byte): not a trial CSV");
    if (!cols) {
      cols = parseHeader(line, source, lineno);
      trial.num_objects = static_cast<int>(cols->obj.size() / 3);
      trial.has_orientation = cols->has_q;
      continue;
    }
    const auto fields = splitFields(line);
    if (fields.size() != cols->count)
      throw InputError(source, lineno, "",
                       fmt::format("expected {} fields as in the header, found {}", cols->count, fields.size()));
    auto num = [&](std::size_t idx) { return parseNumber(fields[idx], source, lineno, cols->names[idx]); };
    const double t = num(cols->t);
    if (!trial.t.empty() && !(t > trial.t.back()))
      throw InputError(source, lineno, "t", fmt::format("time must increase strictly: {} after {}", t, trial.t.back()));
    trial.t.push_back(t);
    trial.ee_position.emplace_back(num(cols->ee[0]), num(cols->ee[1]), num(cols->ee[2]));
    if (cols->has_q) {
      Eigen::Quaterniond q(num(cols->q[3]), num(cols->q[0]), num(cols->q[1]), num(cols->q[2]));
      const double n = q.norm();
      if (n < 1e-6) throw InputError(source, lineno, "ee_qw", "zero quaternion: orientation undefined");
      if (std::abs(n - 1.0) > 0.1)
        throw InputError(source, lineno, "ee_qw", fmt::format("not a unit quaternion (norm {:.4g}, expected 1)", n));
      trial.ee_orientation.push_back(q.normalized());
    }
    const double g = num(cols->goal);
    if (g != std::floor(g) || g < -1.0 || g >= trial.num_objects)
      throw InputError(
          source, lineno, "goal",
          fmt::format("goal must be an object index in [-1, {}], found {}", trial.num_objects - 1, fields[cols->goal]));
    trial.goal.push_back(static_cast<int>(g));
    for (std::size_t k = 0; k < cols->obj.size(); k += 3)
      trial.object_position.emplace_back(num(cols->obj[k]), num(cols->obj[k + 1]), num(cols->obj[k + 2]));
  }
  if (!cols) throw InputError(source, 0, "", "empty file: no header row");
  if (trial.t.empty()) throw InputError(source, 0, "", "no data rows after the header");
  return trial;
}

Trial readTrialCsv(const std::string& path) { return parseTrialCsv(readWholeFile(path), path); }

std::string formatTrialCsv(const Trial& trial) {
  trial.checkConsistent();
  fmt::memory_buffer out;
  for (const auto& [k, v] : trial.metadata) fmt::format_to(std::back_inserter(out), "# {}: {}\n", k, v);
  fmt::format_to(std::back_inserter(out), "t,ee_x,ee_y,ee_z");
  if (trial.has_orientation) fmt::format_to(std::back_inserter(out), ",ee_qx,ee_qy,ee_qz,ee_qw");
  fmt::format_to(std::back_inserter(out), ",goal");
  for (int k = 0; k < trial.num_objects; ++k) fmt::format_to(std::back_inserter(out), ",obj{0}_x,obj{0}_y,obj{0}_z", k);
  for (const auto& name : trial.extra_names) fmt::format_to(std::back_inserter(out), ",{}", name);
  out.push_back('\n');
  const std::size_t ne = trial.extra_names.size();
  for (std::size_t r = 0; r < trial.rows(); ++r) {
    const auto& p = trial.ee_position[r];
    fmt::format_to(std::back_inserter(out), "{:.6f},{:.6f},{:.6f},{:.6f}", trial.t[r], p.x(), p.y(), p.z());
    if (trial.has_orientation) {
      const auto& q = trial.ee_orientation[r];
      fmt::format_to(std::back_inserter(out), ",{:.8f},{:.8f},{:.8f},{:.8f}", q.x(), q.y(), q.z(), q.w());
    }
    fmt::format_to(std::back_inserter(out), ",{}", trial.goal[r]);
    for (int k = 0; k < trial.num_objects; ++k) {
      const auto& o = trial.object(r, k);
      fmt::format_to(std::back_inserter(out), ",{:.6f},{:.6f},{:.6f}", o.x(), o.y(), o.z());
    }
    for (std::size_t j = 0; j < ne; ++j) fmt::format_to(std::back_inserter(out), ",{:.6g}", trial.extra[r * ne + j]);
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

void writeTrialCsv(const std::string& path, const Trial& trial, bool overwrite) {
  writeFileAtomically(path, formatTrialCsv(trial), overwrite);
}

Trial resampleTrial(const Trial& in, double rate_hz, Resample how) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw std::invalid_argument("resampleTrial: rate must be > 0");
  if (in.rows() == 0) throw std::invalid_argument("resampleTrial: empty trial " + in.source);
  in.checkConsistent();
  Trial out;
  out.source = in.source;
  out.metadata = in.metadata;
  out.num_objects = in.num_objects;
  out.has_orientation = in.has_orientation;
  const double t0 = in.t.front();
  const double dt = 1.0 / rate_hz;
  // Bound the output: a recording with absurd stamps must fail clearly, not exhaust memory.
  // 2e7 positions (~0.5 GB) is 6 h at 100 Hz with 7 objects.
  constexpr double kMaxPositions = 2e7;
  const double samples = (in.t.back() - t0) * rate_hz;
  const double max_samples = kMaxPositions / (in.num_objects + 2);
  if (!(samples < max_samples))
    throw InputError(in.source, 0, "t",
                     fmt::format("trial spans {:.6g} s: more than {:.0f} samples at {:g} Hz with {} objects", in.t.back() - t0,
                                 max_samples, rate_hz, in.num_objects));
  const auto n = static_cast<std::size_t>(std::floor(samples + 1e-9)) + 1;
  const auto k = static_cast<std::size_t>(in.num_objects);
  out.t.reserve(n);
  out.ee_position.reserve(n);
  out.goal.reserve(n);
  out.object_position.reserve(n * k);
  std::size_t seg = 0;  // in.t[seg] <= ts < in.t[seg + 1]
  for (std::size_t i = 0; i < n; ++i) {
    const double ts = t0 + static_cast<double>(i) * dt;
    while (seg + 1 < in.rows() && in.t[seg + 1] <= ts) ++seg;
    const std::size_t nxt = std::min(seg + 1, in.rows() - 1);
    const double span = in.t[nxt] - in.t[seg];
    const double a = how == Resample::Linear && span > 0.0 ? std::clamp((ts - in.t[seg]) / span, 0.0, 1.0) : 0.0;
    out.t.push_back(ts);
    out.ee_position.push_back((1.0 - a) * in.ee_position[seg] + a * in.ee_position[nxt]);
    if (in.has_orientation) out.ee_orientation.push_back(in.ee_orientation[seg].slerp(a, in.ee_orientation[nxt]).normalized());
    out.goal.push_back(in.goal[seg]);
    for (std::size_t j = 0; j < k; ++j)
      out.object_position.push_back((1.0 - a) * in.object_position[seg * k + j] + a * in.object_position[nxt * k + j]);
  }
  out.setMeta("resampled_hz", fmt::format("{:g}", rate_hz));
  return out;
}

}  // namespace intentguide
