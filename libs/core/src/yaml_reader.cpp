#include "intentguide/core/yaml_reader.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>

#include "intentguide/core/error.hpp"

namespace intentguide {
namespace {
std::size_t lineOf(const YAML::Mark& m) { return m.line >= 0 ? static_cast<std::size_t>(m.line) + 1 : 0; }
}  // namespace

YAML::Node YamlReader::load(const std::string& yaml) const {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(source_, lineOf(e.mark), "", "YAML syntax: " + e.msg);
  }
}

void YamlReader::fail(const YAML::Node& n, const std::string& key, const std::string& msg) const {
  throw InputError(source_, lineOf(n.Mark()), key, msg, "key");
}

double YamlReader::number(const YAML::Node& n, const std::string& key, double lo, double hi) const {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, key, "expected a number");
  }
  if (!std::isfinite(v) || v < lo || v > hi) fail(n, key, fmt::format("{} is out of range [{:g}, {:g}]", v, lo, hi));
  return v;
}

int YamlReader::integer(const YAML::Node& n, const std::string& key, int lo, int hi) const {
  const double v = number(n, key, lo, hi);
  if (v != std::floor(v)) fail(n, key, fmt::format("expected a whole number, found {}", v));
  return static_cast<int>(v);
}

bool YamlReader::boolean(const YAML::Node& n, const std::string& key) const {
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(n, key, "expected true or false");
  }
}

std::string YamlReader::text(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected a string");
  return n.as<std::string>();
}

Eigen::VectorXd YamlReader::vector(const YAML::Node& n, const std::string& key, int size, double lo, double hi) const {
  if (!n.IsSequence() || n.size() != static_cast<std::size_t>(size)) fail(n, key, fmt::format("expected {} numbers", size));
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = number(n[static_cast<std::size_t>(i)], key, lo, hi);
  return v;
}

Eigen::Matrix3d YamlReader::rotation(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence() || n.size() != 9) fail(n, key, "expected 9 numbers (a row-major 3x3 rotation)");
  Eigen::Matrix3d r;
  for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = number(n[static_cast<std::size_t>(i)], key, -1.0, 1.0);
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0.999)
    fail(n, key, "is not a rotation matrix (orthonormal, determinant +1)");
  return r;
}

void YamlReader::section(const YAML::Node& n, const std::string& path, const std::map<std::string, KeyHandler>& keys) const {
  if (!n.IsMap()) fail(n, path.empty() ? "<root>" : path, "expected a mapping of keys");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) fail(kv.first, path.empty() ? "<root>" : path, "keys must be plain names");
    const std::string k = kv.first.as<std::string>();
    const std::string full = path.empty() ? k : fmt::format("{}.{}", path, k);
    auto it = keys.find(k);
    if (it == keys.end()) fail(kv.first, full, "unknown key");
    it->second(kv.second, full);
  }
}

void YamlReader::guard(const std::function<void()>& body) const {
  try {
    body();
  } catch (const YAML::Exception& e) {
    throw InputError(source_, lineOf(e.mark), "", "invalid configuration: " + e.msg);
  }
}

}  // namespace intentguide
