#pragma once
// Checked reading of YAML configuration files: every value is read through one of these
// helpers, so an unknown key, a wrong type or an out-of-range value becomes an InputError
// naming the file, the line and the dotted key ("shaping.gain").
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>

namespace intentguide {

class YamlReader {
 public:
  using KeyHandler = std::function<void(const YAML::Node&, const std::string&)>;

  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  /// Parses `yaml`; a syntax error is an InputError with the line.
  [[nodiscard]] YAML::Node load(const std::string& yaml) const;

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& msg) const;
  [[nodiscard]] double number(const YAML::Node& n, const std::string& key, double lo, double hi) const;
  [[nodiscard]] int integer(const YAML::Node& n, const std::string& key, int lo, int hi) const;
  [[nodiscard]] bool boolean(const YAML::Node& n, const std::string& key) const;
  [[nodiscard]] std::string text(const YAML::Node& n, const std::string& key) const;
  /// A sequence of exactly `size` numbers, each within [lo, hi].
  [[nodiscard]] Eigen::VectorXd vector(const YAML::Node& n, const std::string& key, int size, double lo, double hi) const;
  /// 9 numbers, row-major, checked to be a proper rotation.
  [[nodiscard]] Eigen::Matrix3d rotation(const YAML::Node& n, const std::string& key) const;
  /// Visits a mapping at `path`: each key must be one of `keys`.
  void section(const YAML::Node& n, const std::string& path, const std::map<std::string, KeyHandler>& keys) const;
  /// Runs `body`, turning any yaml-cpp exception it did not anticipate into an InputError.
  void guard(const std::function<void()>& body) const;

  [[nodiscard]] const std::string& source() const noexcept { return source_; }

 private:
  std::string source_;
};

}  // namespace intentguide
