#pragma once
// The browser console's WebSocket messages (JSON text frames). Everything a client sends is
// checked here before it reaches the loop: size, JSON, type, fields, ranges. Server messages
// are built in server.cpp.
//
// client -> server
//   {"type":"input","seq":N,"target":[x,y,z],"clutch":B}  target: world frame (m), where the
//        pointer puts the EE; clutch held or not. Only the controlling client's count.
//   {"type":"control","action":"request"|"release"}
//   {"type":"settings","guidance":B,"gain":G}             either field optional; gain 0..3
//   {"type":"task","scene":"training"|...,"objects":N,"moving":B}   a new task (all optional)
//   {"type":"reset"}                                       same task, arm back home
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include <Eigen/Core>

namespace intentguide::console {

inline constexpr std::size_t kMaxMessageBytes = 4096;

struct InputMsg {
  long long seq{0};
  Eigen::Vector3d target{Eigen::Vector3d::Zero()};
  bool clutch{false};
};
struct ControlMsg {
  bool request{true};  ///< false: release
};
struct SettingsMsg {
  std::optional<bool> guidance;
  std::optional<double> gain;
};
struct TaskMsg {
  std::optional<std::string> scene;
  std::optional<int> objects;
  std::optional<bool> moving;
};
struct ResetMsg {};

using ClientMessage = std::variant<InputMsg, ControlMsg, SettingsMsg, TaskMsg, ResetMsg>;

/// The message, or the reason it is refused ("field 'target': expected 3 finite numbers").
struct Parsed {
  std::optional<ClientMessage> message;
  std::string error;
};

/// Never throws; bounded time and memory (the text is at most kMaxMessageBytes, else refused
/// unparsed).
[[nodiscard]] Parsed parseClientMessage(std::string_view text) noexcept;

/// Per-client token bucket: `rate` messages per second, bursts up to `burst`.
class RateLimit {
 public:
  RateLimit(double rate, double burst) : rate_(rate), burst_(burst), tokens_(burst) {}
  /// True when a message at time `t` (s, monotonic) is within the limit.
  bool allow(double t) noexcept;

 private:
  double rate_, burst_, tokens_, last_{-1.0};
};

}  // namespace intentguide::console
