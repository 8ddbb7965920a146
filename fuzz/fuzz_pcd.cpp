// libFuzzer target: the PCD path of perception (header checks, PCL's reader, the tabletop
// pipeline on whatever cloud comes out) rejects anything malformed with InputError.
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "intentguide/core/error.hpp"
#include "intentguide/perception/tabletop.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/intentguide_fuzz_" + std::to_string(::getpid()) + ".pcd";
  static intentguide::perception::TabletopPipeline pipe;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const auto cloud = intentguide::perception::loadPcd(path);
    (void)pipe.process(cloud);
  } catch (const intentguide::InputError&) {
  }
  return 0;
}
