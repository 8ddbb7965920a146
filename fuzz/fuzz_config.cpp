// libFuzzer target: the YAML configuration loaders, the runtime's (session) and perception's,
// on the same bytes. Anything wrong must be an InputError; any other exception is a finding.
#include <cstdint>
#include <string>

#include "intentguide/core/error.hpp"
#include "intentguide/perception/config.hpp"
#include "intentguide/session/parameters.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)intentguide::session::parseSessionConfig(text, "fuzz.yaml");
  } catch (const intentguide::InputError&) {
  }
  try {
    (void)intentguide::perception::parsePerceptionConfig(text, "fuzz-perception.yaml");
  } catch (const intentguide::InputError&) {
  }
  return 0;
}
