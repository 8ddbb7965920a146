#pragma once
// Every parameter of a session declared once: its key, type, unit, range, default (the
// SessionConfig member it reads and writes) and one line of doc. From this one table come
// the YAML file's parsing (errors name file, line and key), `intentguide config`'s printout
// (the shipped config/intentguide.yaml), and the ROS nodes' parameters (key with '/' for '.').
#include <Eigen/Core>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "intentguide/session/session.hpp"

namespace intentguide::session {

enum class ParamType { Number, Integer, Boolean, Choice, Vector3, Rotation };

using ParamValue = std::variant<double, int, bool, std::string, Eigen::Vector3d, Eigen::Matrix3d>;

struct Parameter {
  std::string key;  ///< dotted path in the file: "shaping.max_force_n"
  ParamType type{ParamType::Number};
  std::string unit;                  ///< also in the key's name; empty when unitless
  double min{0.0}, max{0.0};         ///< Number, Integer, each Vector3 entry
  std::vector<std::string> choices;  ///< Choice
  std::string doc;                   ///< one line
  std::function<ParamValue(const SessionConfig&)> get;
  std::function<void(SessionConfig&, const ParamValue&)> set;
};

/// The table, in file order.
[[nodiscard]] const std::vector<Parameter>& sessionParameters();

/// Parses YAML text over `base` (defaults when omitted); `source` names it in errors. Unknown
/// keys, wrong types and out-of-range values are InputErrors naming the file, line and key;
/// the cross-checks of checkSessionConfig too.
[[nodiscard]] SessionConfig parseSessionConfig(const std::string& yaml, const std::string& source,
                                               const SessionConfig& base = SessionConfig{});
[[nodiscard]] SessionConfig loadSessionConfig(const std::string& path);
/// The full configuration as YAML, every key with its unit and doc in a comment.
[[nodiscard]] std::string formatSessionConfig(const SessionConfig& config);
/// One parameter from a YAML value's text ("12", "[1, 0, 0]", "fusion"), as from the command
/// line or a ROS parameter server; `source` names where it came from in errors.
void setParameter(SessionConfig& config, const std::string& key, const std::string& yaml_value, const std::string& source);

}  // namespace intentguide::session
