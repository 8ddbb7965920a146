#include "intentguide/console/protocol.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "intentguide/sim/scenes.hpp"

namespace intentguide::console {
namespace {

using json = nlohmann::json;

struct Refused {
  std::string why;
};

const json& field(const json& j, const char* name) {
  const auto it = j.find(name);
  if (it == j.end()) throw Refused{std::string("missing field '") + name + "'"};
  return *it;
}

bool boolean(const json& v, const char* name) {
  if (!v.is_boolean()) throw Refused{std::string("field '") + name + "': expected true or false"};
  return v.get<bool>();
}

double number(const json& v, const char* name, double lo, double hi) {
  if (!v.is_number()) throw Refused{std::string("field '") + name + "': expected a number"};
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi)
    throw Refused{std::string("field '") + name + "': expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "]"};
  return x;
}

void onlyFields(const json& j, std::initializer_list<const char*> allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    if (std::none_of(allowed.begin(), allowed.end(), [&key](const char* a) { return key == a; }))
      throw Refused{"unknown field '" + key.substr(0, 40) + "'"};
  }
}

ClientMessage parse(const json& j) {
  if (!j.is_object()) throw Refused{"expected a JSON object"};
  const json& type = field(j, "type");
  if (!type.is_string()) throw Refused{"field 'type': expected a string"};
  const std::string t = type.get<std::string>();
  if (t == "input") {
    onlyFields(j, {"type", "seq", "target", "clutch"});
    InputMsg m;
    m.seq = static_cast<long long>(number(field(j, "seq"), "seq", 0, 9e15));
    const json& target = field(j, "target");
    if (!target.is_array() || target.size() != 3) throw Refused{"field 'target': expected [x, y, z]"};
    for (int i = 0; i < 3; ++i) m.target[i] = number(target[static_cast<std::size_t>(i)], "target", -2.0, 2.0);
    m.clutch = boolean(field(j, "clutch"), "clutch");
    return m;
  }
  if (t == "control") {
    onlyFields(j, {"type", "action"});
    const json& a = field(j, "action");
    if (a == "request") return ControlMsg{true};
    if (a == "release") return ControlMsg{false};
    throw Refused{"field 'action': expected \"request\" or \"release\""};
  }
  if (t == "settings") {
    onlyFields(j, {"type", "guidance", "gain"});
    SettingsMsg m;
    if (j.contains("guidance")) m.guidance = boolean(j["guidance"], "guidance");
    if (j.contains("gain")) m.gain = number(j["gain"], "gain", 0.0, 3.0);
    return m;
  }
  if (t == "task") {
    onlyFields(j, {"type", "scene", "objects", "moving"});
    TaskMsg m;
    if (j.contains("scene")) {
      if (!j["scene"].is_string()) throw Refused{"field 'scene': expected a scene name"};
      const auto s = j["scene"].get<std::string>();
      const auto& names = sim::sceneNames();
      if (std::find(names.begin(), names.end(), s) == names.end())
        throw Refused{"field 'scene': unknown scene '" + s.substr(0, 40) + "'"};
      m.scene = s;
    }
    if (j.contains("objects")) m.objects = static_cast<int>(number(j["objects"], "objects", 1, 7));
    if (j.contains("moving")) m.moving = boolean(j["moving"], "moving");
    return m;
  }
  if (t == "reset") {
    onlyFields(j, {"type"});
    return ResetMsg{};
  }
  throw Refused{"unknown message type '" + t.substr(0, 40) + "'"};
}

}  // namespace

Parsed parseClientMessage(std::string_view text) noexcept {
  if (text.size() > kMaxMessageBytes)
    return {std::nullopt, "message of " + std::to_string(text.size()) + " bytes (at most 4096)"};
  try {
    const json j = json::parse(text, nullptr, true, false);  // exceptions on, no comments
    return {parse(j), ""};
  } catch (const Refused& r) {
    return {std::nullopt, r.why};
  } catch (const json::exception& e) {
    return {std::nullopt, std::string("not JSON: ") + e.what()};
  } catch (const std::exception& e) {
    return {std::nullopt, e.what()};
  }
}

bool RateLimit::allow(double t) noexcept {
  if (last_ >= 0.0) tokens_ = std::min(burst_, tokens_ + (t - last_) * rate_);
  last_ = t;
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

}  // namespace intentguide::console
