// libFuzzer target: the model file loader rejects anything malformed with InputError.
#include <cstdint>
#include <string>

#include "intentguide/core/error.hpp"
#include "intentguide/intent/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)intentguide::intent::parseModel(std::string(reinterpret_cast<const char*>(data), size), "fuzz.igm");
  } catch (const intentguide::InputError&) {
  }
  return 0;
}
