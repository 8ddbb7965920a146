// libFuzzer target: the ROS 1 bag reader (ros/src/bag_reader.cpp) that `intentguide bag2trials`
// streams .bag files with: the bytes are the file. Seeds: bags written by python3-rosbag with
// chunks uncompressed, bz2 and lz4. Anything wrong must be an InputError; any other exception,
// a crash, a hang or memory beyond the file's own size is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "bag_reader.hpp"
#include "intentguide/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string file = "/tmp/fuzz_ros1_bag_" + std::to_string(::getpid()) + ".bag";
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    (void)intentguide::rosbridge::readBag(file, {});
    (void)intentguide::rosbridge::readBag(file, {"/ee"});
  } catch (const intentguide::InputError&) {
  }
  std::remove(file.c_str());
  return 0;
}
