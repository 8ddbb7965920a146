// libFuzzer target: the YAML runtime configuration loader.
#include <cstdint>
#include <string>

#include "intentguide/core/error.hpp"
#include "intentguide/runtime/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)intentguide::runtime::parseRuntimeConfig(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const intentguide::InputError&) {
  }
  return 0;
}
