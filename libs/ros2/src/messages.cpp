#include "intentguide/ros2/messages.hpp"

#include <cmath>

namespace intentguide::ros2 {

Time toTime(double seconds) {
  const double whole = std::floor(seconds);
  auto ns = static_cast<std::int64_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<std::int64_t>(whole);
  if (ns >= 1000000000) ++sec, ns -= 1000000000;
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(ns)};
}

}  // namespace intentguide::ros2
