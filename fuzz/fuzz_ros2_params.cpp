// libFuzzer target: the ROS 2 node's parameters (ros2/src/params.cpp), as `ros2 run` and
// `ros2 launch` hand them over: a parameter file (--params-file) and -p name:=value overrides.
// The bytes are the file, except lines that start with '@', each passed as `-p <rest>`.
// Anything wrong must be an InputError; any other exception, a crash or a hang is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "intentguide/core/error.hpp"
#include "params.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string file = "/tmp/fuzz_ros2_params_" + std::to_string(::getpid()) + ".yaml";
  const std::string in(reinterpret_cast<const char*>(data), size);
  std::string text;
  std::vector<std::string> args{"--ros-args", "--params-file", file};
  std::size_t begin = 0;
  while (begin < in.size()) {
    std::size_t end = in.find('\n', begin);
    if (end == std::string::npos) end = in.size();
    const std::string line = in.substr(begin, end - begin);
    if (!line.empty() && line[0] == '@') {
      args.emplace_back("-p");
      args.push_back(line.substr(1));
    } else {
      text += line;
      text += '\n';
    }
    begin = end + 1;
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  intentguide::ros2node::NodeParams params;
  try {
    (void)intentguide::ros2node::parseNodeArgs(args, params);
  } catch (const intentguide::InputError&) {
  }
  std::remove(file.c_str());
  return 0;
}
