// libFuzzer target: the Keras HDF5 importer (through a file, as HDF5 reads files).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "intentguide/core/error.hpp"
#include "intentguide/intent/keras_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/intentguide_fuzz_keras_" + std::to_string(getpid()) + ".h5";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  try {
    (void)intentguide::intent::importKeras(path);
  } catch (const intentguide::InputError&) {
  }
  return 0;
}
