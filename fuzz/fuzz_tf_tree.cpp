// libFuzzer target: the ROS 2 node's transform tree (ros2/src/tf_tree.cpp), which /tf and
// /tf_static feed from any publisher. The bytes are a program: set an edge between two of 12
// names (or a fresh one, to flood the tree) with a pose read from the bytes (NaN, huge,
// non-unit quaternions included), or look a pair up. Checked: at most kMaxFrames frames, every
// lookup a finite pose with a unit quaternion, a frame in itself the identity.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "intentguide/core/tf_tree.hpp"

namespace {

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  bool more() const { return n > 0; }
  std::uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  double number() {
    if (n < sizeof(double)) return static_cast<double>(byte()) / 16.0;
    double d;
    std::memcpy(&d, p, sizeof d);
    p += sizeof d;
    n -= sizeof d;
    return d;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using intentguide::TfTree;
  TfTree tree;
  Reader r{data, size};
  int fresh = 0;
  const auto name = [&](std::uint8_t b) {
    if (b % 16 == 15) return "new" + std::to_string(fresh++);
    return b % 16 == 14 ? std::string() : "f" + std::to_string(b % 12);
  };
  while (r.more()) {
    const std::uint8_t op = r.byte();
    const std::string a = name(r.byte()), b = name(r.byte());
    if (op % 4 != 3) {
      intentguide::Pose pose;
      pose.position = {r.number(), r.number(), r.number()};
      pose.orientation.coeffs() << r.number(), r.number(), r.number(), r.number();
      if (op % 4 == 1 && pose.orientation.norm() > 0) pose.orientation.normalize();
      (void)tree.set(a, b, pose, r.number(), op % 2 == 0);
    } else if (const auto l = tree.lookup(a, b)) {
      const auto& t = l->target_T_source;
      if (!t.position.allFinite() || !t.orientation.coeffs().allFinite() || std::abs(t.orientation.norm() - 1.0) > 1e-6)
        __builtin_trap();
      if (a == b && (t.position.norm() > 1e-9 || std::abs(std::abs(t.orientation.w()) - 1.0) > 1e-9)) __builtin_trap();
    }
    if (tree.frames() > TfTree::kMaxFrames) __builtin_trap();
  }
  (void)tree.describe(12);
  return 0;
}
