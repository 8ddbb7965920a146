// libFuzzer target: the console's WebSocket message parser (every client message goes through it).
#include <cstdint>
#include <string_view>

#include "intentguide/console/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto p = intentguide::console::parseClientMessage(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!p.message && p.error.empty()) __builtin_trap();  // a refusal always says why
  return 0;
}
