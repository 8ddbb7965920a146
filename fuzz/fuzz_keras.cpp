// libFuzzer target: the Keras HDF5 importer (through a file, as HDF5 reads files).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "intentguide/core/error.hpp"
#include "intentguide/intent/keras_import.hpp"

// The importer runs here in this process (so libFuzzer sees HDF5's coverage) under the same
// address-space bound as in a child; an allocation past it must fail as malloc does (NULL,
// then a clean HDF5 error), not abort as ASan's allocator does by default.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/intentguide_fuzz_keras_" + std::to_string(getpid()) + ".h5";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  try {
    intentguide::intent::KerasImportOptions bounded;
    bounded.memory_limit_mb = 256;
    bounded.isolation = intentguide::intent::KerasIsolation::InProcess;
    (void)intentguide::intent::importKeras(path, bounded);
  } catch (const intentguide::InputError& e) {
    if (std::getenv("FUZZ_KERAS_VERBOSE")) std::fprintf(stderr, "%s\n", e.what());
  }
  return 0;
}
