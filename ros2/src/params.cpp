#include "params.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"
#include "intentguide/session/parameters.hpp"

namespace intentguide::ros2node {
namespace {

struct Value {
  std::string name;  ///< as given
  YAML::Node node;
  std::string source;  ///< file or "-p"
  std::size_t line{0};
};

InputError bad(const Value& v, const std::string& msg) { return InputError(v.source, v.line, v.name, msg, "parameter"); }

template <class T>
T as(const Value& v, const char* what) {
  try {
    return v.node.as<T>();
  } catch (const YAML::Exception&) {
    throw bad(v, fmt::format("expected {}", what));
  }
}

void flatten(const YAML::Node& n, const std::string& prefix, const std::string& file, std::vector<Value>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar(), file, out);
    return;
  }
  out.push_back({prefix, n, file, static_cast<std::size_t>(n.Mark().line + 1)});
}

void readParamsFile(const std::string& file, std::vector<Value>& out) {
  const std::string text = readWholeFile(file, kMaxConfigBytes);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, static_cast<std::size_t>(e.mark.line + 1), "", e.msg);
  }
  bool found = false;
  if (root.IsMap())
    for (const auto& kv : root) {
      const std::string node = kv.first.Scalar();
      if (node != "intentguide" && node != "/intentguide" && node != "/**") continue;
      const YAML::Node params = kv.second.IsMap() ? kv.second["ros__parameters"] : YAML::Node();
      if (!params || !params.IsMap())
        throw InputError(file, static_cast<std::size_t>(kv.second.Mark().line + 1), node, "expected a ros__parameters: map",
                         "key");
      flatten(params, "", file, out);
      found = true;
    }
  if (!found)
    throw InputError(file, 1, "",
                     "not a ROS 2 parameter file for this node: expected `intentguide:` (or `/**:`) then `ros__parameters:`");
}

std::string yamlText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

}  // namespace

std::string usage() {
  return "usage: intentguide_ros2_node [--sim] [--duration S] [--ros-args] [--params-file FILE] [-p name:=value]...\n"
         "  node parameters: sim, config, perception_config, model, frame_id, ee_source (topic|joints|tf), ee_frame, "
         "joint_names,\n"
         "    robot_output (joint_velocity|twist|both), marker_rate_hz, sim_scene, sim_operator, sim_seed, duration\n"
         "  session parameters: every key of config/intentguide.yaml, dotted (shaping.max_force_n, robot.rate_hz, ...)\n"
         "  ROS_DOMAIN_ID selects the DDS domain (0 when unset).\n";
}

bool parseNodeArgs(const std::vector<std::string>& args, NodeParams& out) {
  std::vector<Value> values;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw InputError("command line", 0, a, "needs a value", "option");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      fmt::print("{}", usage());
      return false;
    }
    if (a == "--ros-args" || a == "--") continue;
    if (a == "--sim") {
      values.push_back({"sim", YAML::Node(true), "command line", 0});
    } else if (a == "--duration") {
      values.push_back({"duration", YAML::Load(next()), "command line", 0});
    } else if (a == "--params-file") {
      readParamsFile(next(), values);
    } else if (a == "-p" || a == "--param") {
      const std::string& kv = next();
      const auto eq = kv.find(":=");
      if (eq == std::string::npos || eq == 0) throw InputError("command line", 0, kv, "expected -p name:=value", "option");
      YAML::Node node;
      try {
        node = YAML::Load(kv.substr(eq + 2));
      } catch (const YAML::Exception& e) {
        throw InputError("command line", 0, kv.substr(0, eq), "the value is not YAML: " + e.msg, "parameter");
      }
      values.push_back({kv.substr(0, eq), node, "-p", 0});
    } else {
      throw InputError("command line", 0, a, "unknown argument\n" + usage(), "option");
    }
  }
  // The session file first, whichever order the values came in.
  for (const auto& v : values)
    if (v.name == "config") out.config = as<std::string>(v, "a file name");
  out.session = out.config.empty() ? session::SessionConfig{} : session::loadSessionConfig(out.config);
  const auto& table = session::sessionParameters();
  for (const auto& v : values) {
    std::string key = v.name;
    std::replace(key.begin(), key.end(), '/', '.');
    if (key == "config") continue;
    if (key == "sim")
      out.sim = as<bool>(v, "true or false");
    else if (key == "perception_config")
      out.perception_config = as<std::string>(v, "a file name");
    else if (key == "model")
      out.model = as<std::string>(v, "a file name");
    else if (key == "frame_id")
      out.frame_id = as<std::string>(v, "a frame name");
    else if (key == "ee_source")
      out.ee_source = as<std::string>(v, "topic, joints or tf");
    else if (key == "ee_frame")
      out.ee_frame = as<std::string>(v, "a frame name");
    else if (key == "joint_names")
      out.joint_names = as<std::vector<std::string>>(v, "a list of 6 joint names");
    else if (key == "robot_output")
      out.robot_output = as<std::string>(v, "joint_velocity, twist or both");
    else if (key == "marker_rate_hz")
      out.marker_rate = as<double>(v, "Hz");
    else if (key == "sim_scene")
      out.sim_scene = as<std::string>(v, "a scene name");
    else if (key == "sim_operator")
      out.sim_operator = as<std::string>(v, "an operator profile");
    else if (key == "sim_seed")
      out.sim_seed = as<int>(v, "an integer");
    else if (key == "duration")
      out.duration = as<double>(v, "seconds");
    else if (std::any_of(table.begin(), table.end(), [&](const session::Parameter& p) { return p.key == key; }))
      session::setParameter(out.session, key, yamlText(v.node), v.line ? fmt::format("{}:{}", v.source, v.line) : v.source);
    else
      throw bad(v, "unknown parameter (intentguide_ros2_node --help lists them)");
  }
  if (out.ee_source != "topic" && out.ee_source != "joints" && out.ee_source != "tf")
    throw InputError("parameters", 0, "ee_source", fmt::format("must be topic, joints or tf, found '{}'", out.ee_source),
                     "parameter");
  if (out.ee_source == "tf" && (out.ee_frame.empty() || out.ee_frame == out.frame_id))
    throw InputError("parameters", 0, "ee_frame", "must name a frame other than frame_id", "parameter");
  if (out.robot_output != "joint_velocity" && out.robot_output != "twist" && out.robot_output != "both")
    throw InputError("parameters", 0, "robot_output",
                     fmt::format("must be joint_velocity, twist or both, found '{}'", out.robot_output), "parameter");
  if (out.joint_names.size() != 6) throw InputError("parameters", 0, "joint_names", "must list the 6 UR5 joints", "parameter");
  if (!(out.duration >= 0.0)) throw InputError("parameters", 0, "duration", "must be >= 0 s", "parameter");
  if (!(out.marker_rate >= 0.0 && out.marker_rate <= 1000.0))
    throw InputError("parameters", 0, "marker_rate_hz", "must be in [0, 1000] Hz", "parameter");
  try {
    session::checkSessionConfig(out.session);
  } catch (const std::invalid_argument& e) {  // a cross-check of several parameters ("robot_rate: ... guidance_rate")
    throw InputError("parameters", 0, "", e.what(), "parameter");
  }
  return true;
}

}  // namespace intentguide::ros2node
