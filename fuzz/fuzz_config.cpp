// libFuzzer target: the YAML runtime configuration loader.
#include <cstdint>
#include <string>

#include "intentguide/core/error.hpp"
#include "intentguide/session/parameters.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)intentguide::session::parseSessionConfig(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const intentguide::InputError&) {
  }
  return 0;
}
