// libFuzzer target: the ROS 2 CDR decoder (bags and DDS samples). The first byte picks the
// message type, the rest is the CDR (header included).
#include <cstdint>
#include <span>

#include "intentguide/ros2/cdr.hpp"
#include "intentguide/ros2/messages.hpp"

namespace r2 = intentguide::ros2;

template <class M>
void tryDecode(std::span<const std::uint8_t> bytes) {
  M m;
  try {
    r2::decode(bytes, m);
    (void)r2::encode(m);
  } catch (const r2::CdrError&) {
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::span<const std::uint8_t> bytes(data + 1, size - 1);
  switch (data[0] % 8) {
    case 0: tryDecode<r2::PoseStamped>(bytes); break;
    case 1: tryDecode<r2::PoseArray>(bytes); break;
    case 2: tryDecode<r2::JointState>(bytes); break;
    case 3: tryDecode<r2::PointCloud2>(bytes); break;
    case 4: tryDecode<r2::Log>(bytes); break;
    case 5: tryDecode<r2::TFMessage>(bytes); break;
    case 6: tryDecode<r2::Float32MultiArray>(bytes); break;
    default: tryDecode<r2::String>(bytes); break;
  }
  return 0;
}
