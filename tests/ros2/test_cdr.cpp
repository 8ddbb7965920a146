// The project's CDR against bytes written by real ROS 2 (../shared/data/ros2, README there):
// every message of the rosbag2 test bags decodes to the documented values and encodes back to
// the same bytes outside padding (real ROS 2 leaves padding unzeroed).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "intentguide/core/error.hpp"
#include "intentguide/ros2/bag.hpp"
#include "intentguide/ros2/cdr.hpp"
#include "intentguide/ros2/messages.hpp"

namespace r2 = intentguide::ros2;
namespace {

const std::string kRos2 = std::string(INTENTGUIDE_SHARED_DATA) + "/ros2";
const std::string kTalker = kRos2 + "/bags/rosbag2/rosbag2_py/test/resources/sqlite3/talker/talker.db3";
const std::string kCdrTest = kRos2 + "/bags/rosbag2/rosbag2_tests/resources/sqlite3/cdr_test/cdr_test_0.db3";
const std::string kSample = kRos2 + "/bags/rosbag2.js/sample.db3";

std::vector<std::uint8_t> fromHex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

// Decodes, re-encodes, and compares with the original outside the writer's padding bytes.
template <class M>
M roundTrip(const std::vector<std::uint8_t>& bytes) {
  M m;
  r2::decode(bytes, m);
  r2::CdrWriter w;
  w(m);
  const auto& again = w.bytes();
  EXPECT_LE(again.size(), bytes.size());
  EXPECT_GE(again.size() + 3, bytes.size());  // the recorded size may be rounded up to 4
  for (std::size_t i = 0; i < std::min(again.size(), bytes.size()); ++i)
    if (!w.padding()[i]) {
      EXPECT_EQ(again[i], bytes[i]) << "byte " << i << " of " << typeid(M).name();
    }
  return m;
}

// test_msgs (test fixtures of ROS 2, not spoken by the node): here rather than in messages.hpp.
struct BasicTypes {
  bool bool_value{};
  std::uint8_t byte_value{}, char_value{};
  float float32_value{};
  double float64_value{};
  std::int8_t int8_value{};
  std::uint8_t uint8_value{};
  std::int16_t int16_value{};
  std::uint16_t uint16_value{};
  std::int32_t int32_value{};
  std::uint32_t uint32_value{};
  std::int64_t int64_value{};
  std::uint64_t uint64_value{};
};
template <class A>
void fields(A& a, BasicTypes& m) {
  a(m.bool_value), a(m.byte_value), a(m.char_value), a(m.float32_value), a(m.float64_value), a(m.int8_value), a(m.uint8_value),
      a(m.int16_value), a(m.uint16_value), a(m.int32_value), a(m.uint32_value), a(m.int64_value), a(m.uint64_value);
}
using Defaults = BasicTypes;  // same fields, with defaults in Defaults.msg
struct Constants {            // only constants: ROS 2's IDL gives it one placeholder member
  std::uint8_t structure_needs_at_least_one_member{};
};
template <class A>
void fields(A& a, Constants& m) {
  a(m.structure_needs_at_least_one_member);
}
struct Arrays {
  std::array<bool, 3> bool_values{}, bool_values_default{};
  std::array<std::uint8_t, 3> byte_values{}, char_values{}, byte_values_default{}, char_values_default{};
  std::array<float, 3> float32_values{}, float32_values_default{};
  std::array<double, 3> float64_values{}, float64_values_default{};
  std::array<std::int8_t, 3> int8_values{}, int8_values_default{};
  std::array<std::uint8_t, 3> uint8_values{}, uint8_values_default{};
  std::array<std::int16_t, 3> int16_values{}, int16_values_default{};
  std::array<std::uint16_t, 3> uint16_values{}, uint16_values_default{};
  std::array<std::int32_t, 3> int32_values{}, int32_values_default{};
  std::array<std::uint32_t, 3> uint32_values{}, uint32_values_default{};
  std::array<std::int64_t, 3> int64_values{}, int64_values_default{};
  std::array<std::uint64_t, 3> uint64_values{}, uint64_values_default{};
  std::array<std::string, 3> string_values{}, string_values_default{};
  std::array<BasicTypes, 3> basic_types_values{};
  std::array<Constants, 3> constants_values{};
  std::array<Defaults, 3> defaults_values{};
  std::int32_t alignment_check{};
};
template <class A>
void fields(A& a, Arrays& m) {  // the order of Arrays.msg
  a(m.bool_values), a(m.byte_values), a(m.char_values), a(m.float32_values), a(m.float64_values), a(m.int8_values),
      a(m.uint8_values), a(m.int16_values), a(m.uint16_values), a(m.int32_values), a(m.uint32_values), a(m.int64_values),
      a(m.uint64_values), a(m.string_values), a(m.basic_types_values), a(m.constants_values), a(m.defaults_values),
      a(m.bool_values_default), a(m.byte_values_default), a(m.char_values_default), a(m.float32_values_default),
      a(m.float64_values_default), a(m.int8_values_default), a(m.uint8_values_default), a(m.int16_values_default),
      a(m.uint16_values_default), a(m.int32_values_default), a(m.uint32_values_default), a(m.int64_values_default),
      a(m.uint64_values_default), a(m.string_values_default), a(m.alignment_check);
}

// Defaults.msg's default values.
void expectDefaults(const BasicTypes& d) {
  EXPECT_TRUE(d.bool_value);
  EXPECT_EQ(d.byte_value, 50);
  EXPECT_EQ(d.char_value, 100);
  EXPECT_EQ(d.float32_value, 1.125f);
  EXPECT_EQ(d.float64_value, 1.125);
  EXPECT_EQ(d.int8_value, -50);
  EXPECT_EQ(d.uint8_value, 200);
  EXPECT_EQ(d.int16_value, -1000);
  EXPECT_EQ(d.uint16_value, 2000);
  EXPECT_EQ(d.int32_value, -30000);
  EXPECT_EQ(d.uint32_value, 60000u);
  EXPECT_EQ(d.int64_value, -40000000);
  EXPECT_EQ(d.uint64_value, 50000000u);
}

}  // namespace

TEST(Ros2Cdr, TalkerStringsAndLogsDecodeAndReencode) {
  const auto topics = r2::readBagTopics(kTalker);
  ASSERT_EQ(topics.size(), 3u);
  const auto messages = r2::readBagMessages(kTalker);
  ASSERT_EQ(messages.size(), 20u);
  int strings = 0, logs = 0;
  for (const auto& m : messages) {
    if (m.topic == "/topic") {
      ASSERT_EQ(m.type, "std_msgs/msg/String");
      const auto s = roundTrip<r2::String>(m.data);
      EXPECT_EQ(s.data, "Hello, world! " + std::to_string(strings));
      if (strings == 0) {
        EXPECT_EQ(m.data, fromHex("000100001000000048656C6C6F2C20776F726C6421203000"));  // README's bytes
      }
      ++strings;
    } else {
      ASSERT_EQ(m.topic, "/rosout");
      const auto log = roundTrip<r2::Log>(m.data);
      EXPECT_EQ(log.level, 20);  // INFO
      EXPECT_EQ(log.name, "minimal_publisher");
      EXPECT_EQ(log.msg, "Publishing: 'Hello, world! " + std::to_string(logs) + "'");
      EXPECT_EQ(log.function, "operator()");
      EXPECT_NE(log.file.find("minimal_publisher/lambda.cpp"), std::string::npos);
      EXPECT_EQ(log.line, 38u);
      EXPECT_NEAR(r2::toSeconds(log.stamp), 1e-9 * static_cast<double>(m.time_ns), 0.01);  // stamped as recorded
      ++logs;
    }
  }
  EXPECT_EQ(strings, 10);
  EXPECT_EQ(logs, 10);
}

TEST(Ros2Cdr, BasicTypesAndThe696ByteArrays) {
  const auto messages = r2::readBagMessages(kCdrTest);
  ASSERT_EQ(messages.size(), 7u);
  int basic = 0, arrays = 0;
  for (const auto& m : messages) {
    if (m.topic == "/test_topic") {
      ASSERT_EQ(m.data.size(), 52u);
      const auto b = roundTrip<BasicTypes>(m.data);
      EXPECT_EQ(b.int32_value, 123);
      EXPECT_FALSE(b.bool_value);
      EXPECT_EQ(b.float64_value, 0.0);
      EXPECT_EQ(b.uint64_value, 0u);
      ++basic;
    } else {
      ASSERT_EQ(m.topic, "/array_topic");
      ASSERT_EQ(m.data.size(), 696u);
      const auto a = roundTrip<Arrays>(m.data);
      EXPECT_EQ(a.bool_values, (std::array<bool, 3>{true, false, true}));
      EXPECT_EQ(a.string_values, (std::array<std::string, 3>{"Complex Hello1", "Complex Hello2", "Complex Hello3"}));
      for (const auto& b : a.basic_types_values) {  // default-constructed: zeros
        EXPECT_FALSE(b.bool_value);
        EXPECT_EQ(b.int64_value, 0);
        EXPECT_EQ(b.float64_value, 0.0);
      }
      for (const auto& d : a.defaults_values) expectDefaults(d);
      // Arrays.msg's *_default values.
      EXPECT_EQ(a.bool_values_default, (std::array<bool, 3>{false, true, false}));
      EXPECT_EQ(a.byte_values_default, (std::array<std::uint8_t, 3>{0, 1, 255}));
      EXPECT_EQ(a.char_values_default, (std::array<std::uint8_t, 3>{0, 1, 127}));
      EXPECT_EQ(a.float32_values_default, (std::array<float, 3>{1.125f, 0.0f, -1.125f}));
      EXPECT_EQ(a.float64_values_default, (std::array<double, 3>{3.1415, 0.0, -3.1415}));
      EXPECT_EQ(a.int8_values_default, (std::array<std::int8_t, 3>{0, 127, -128}));
      EXPECT_EQ(a.int16_values_default, (std::array<std::int16_t, 3>{0, 32767, -32768}));
      EXPECT_EQ(a.uint16_values_default, (std::array<std::uint16_t, 3>{0, 1, 65535}));
      EXPECT_EQ(a.int32_values_default, (std::array<std::int32_t, 3>{0, 2147483647, -2147483647 - 1}));
      EXPECT_EQ(a.uint32_values_default, (std::array<std::uint32_t, 3>{0, 1, 4294967295u}));
      EXPECT_EQ(a.int64_values_default, (std::array<std::int64_t, 3>{0, INT64_MAX, INT64_MIN}));
      EXPECT_EQ(a.uint64_values_default, (std::array<std::uint64_t, 3>{0, 1, UINT64_MAX}));
      EXPECT_EQ(a.string_values_default, (std::array<std::string, 3>{"", "max value", "min value"}));
      EXPECT_EQ(a.alignment_check, 0);
      ++arrays;
    }
  }
  EXPECT_EQ(basic, 3);
  EXPECT_EQ(arrays, 4);
}

TEST(Ros2Cdr, DashingImuWithCovariances) {
  const auto messages = r2::readBagMessages(kSample, {"/imu"});
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_TRUE(r2::sameRosType(messages[0].type, r2::RosType<r2::Imu>::ros));  // "sensor_msgs/Imu", Dashing style
  ASSERT_EQ(messages[0].data.size(), 332u);
  const auto imu = roundTrip<r2::Imu>(messages[0].data);
  const auto& q = imu.orientation;
  EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-6);  // a real IMU's unit quaternion
  EXPECT_FALSE(imu.header.frame_id.empty());
  EXPECT_GT(imu.header.stamp.sec, 1500000000);           // a real clock (2017 or later)
  EXPECT_LT(std::abs(imu.linear_acceleration.z), 20.0);  // m/s², gravity-sized
}

TEST(Ros2Cdr, TurtlesimTfMessageHex) {
  std::ifstream in(kRos2 + "/cdr_hex/tf2_msgs-TFMessage-turtlesim.txt");
  std::string line, hex;
  while (std::getline(in, line))
    if (line.rfind("hex: ", 0) == 0) hex = line.substr(5);
  ASSERT_FALSE(hex.empty());
  const auto tf = roundTrip<r2::TFMessage>(fromHex(hex));
  ASSERT_EQ(tf.transforms.size(), 1u);
  const auto& t = tf.transforms[0];
  EXPECT_EQ(t.header.stamp.sec, 1638821672);
  EXPECT_EQ(t.header.stamp.nanosec, 836230505u);
  EXPECT_EQ(t.header.frame_id, "turtle1");
  EXPECT_EQ(t.child_frame_id, "turtle1_ahead");
  EXPECT_EQ(t.transform.translation.x, 1.0);
  EXPECT_EQ(t.transform.translation.y, 0.0);
  EXPECT_EQ(t.transform.rotation.w, 1.0);
  EXPECT_EQ(r2::encode(tf), fromHex(hex));  // this one has zeroed padding: the very same bytes
}

TEST(Ros2Cdr, NodeMessagesHaveTheRos2Layout) {
  // WrenchStamped: Header (stamp 8, frame_id "handle" 4+7, pad to 8) then 6 float64.
  r2::WrenchStamped w;
  w.header.stamp = r2::toTime(12.5);
  w.header.frame_id = "handle";
  w.wrench.force = {1.0, -2.0, 3.0};
  const auto bytes = r2::encode(w);
  EXPECT_EQ(bytes.size(), 4u + 8 + 4 + 7 + 5 + 48);
  EXPECT_EQ(bytes[4 + 8], 7);  // string length with the NUL
  r2::WrenchStamped back;
  r2::decode(bytes, back);
  EXPECT_EQ(back.header.stamp.sec, 12);
  EXPECT_EQ(back.header.stamp.nanosec, 500000000u);
  EXPECT_EQ(back.wrench.force.y, -2.0);
  EXPECT_EQ(r2::RosType<r2::WrenchStamped>::dds, std::string("geometry_msgs::msg::dds_::WrenchStamped_"));
  EXPECT_EQ(r2::RosType<r2::Float32MultiArray>::ros, std::string("std_msgs/msg/Float32MultiArray"));
}

TEST(Ros2Cdr, MalformedBytesAreRefusedWithTheOffset) {
  r2::String s;
  EXPECT_THROW(r2::decode(std::vector<std::uint8_t>{0x00, 0x01}, s), r2::CdrError);                       // no header
  EXPECT_THROW(r2::decode(std::vector<std::uint8_t>{0x00, 0x07, 0, 0, 1, 0, 0, 0, 0}, s), r2::CdrError);  // XCDR2 / PL: refused
  // A string count beyond the buffer: refused before allocating.
  try {
    r2::decode(std::vector<std::uint8_t>{0x00, 0x01, 0, 0, 0xff, 0xff, 0xff, 0x7f, 'a', 0}, s);
    FAIL();
  } catch (const r2::CdrError& e) {
    EXPECT_EQ(e.offset(), 8u);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
  // Not NUL-terminated.
  EXPECT_THROW(r2::decode(std::vector<std::uint8_t>{0x00, 0x01, 0, 0, 2, 0, 0, 0, 'a', 'b'}, s), r2::CdrError);
  // A sequence of 2^31 poses in 8 bytes: refused, no 2^31-element allocation.
  r2::PoseArray a;
  EXPECT_THROW(r2::decode(std::vector<std::uint8_t>{0x00, 0x01, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x80}, a),
               r2::CdrError);
  // Bytes left over: a different type.
  r2::Bool b;
  EXPECT_THROW(r2::decode(std::vector<std::uint8_t>{0x00, 0x01, 0, 0, 1, 0, 0, 0, 9, 9, 9, 9}, b), r2::CdrError);
  // A bool of 2.
  EXPECT_THROW(r2::decode(std::vector<std::uint8_t>{0x00, 0x01, 0, 0, 2}, b), r2::CdrError);
  // Big endian is read.
  r2::Int32 i;
  r2::decode(std::vector<std::uint8_t>{0x00, 0x00, 0, 0, 0, 0, 1, 2}, i);
  EXPECT_EQ(i.data, 258);
}

TEST(Ros2Bag, McapAndNonBagsAreRefusedByName) {
  try {
    (void)r2::readBagMessages(kRos2 + "/bags/rosbag2/rosbag2_py/test/resources/mcap/talker/talker.mcap");
    FAIL();
  } catch (const intentguide::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("MCAP"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("talker.mcap"), std::string::npos);
  }
  const auto junk = std::filesystem::temp_directory_path() / "intentguide_not_a_bag.db3";
  std::ofstream(junk) << "hello, not sqlite\n";
  EXPECT_THROW((void)r2::readBagMessages(junk.string()), intentguide::InputError);
  std::filesystem::remove(junk);
  // A folder: the bag as `ros2 bag record` writes it.
  EXPECT_EQ(r2::readBagMessages(std::filesystem::path(kTalker).parent_path().string()).size(), 20u);
}
