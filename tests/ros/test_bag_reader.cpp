// The ROS 1 bag reader (ros/src/bag_reader.cpp) and bag2trials, on bags written here byte by
// byte from the format's documentation (http://wiki.ros.org/Bags/Format/2.0): records at the
// top level and inside chunks (none, bz2), a topic filter, truncation, bags larger than 2 GiB
// (camera images), streamed record by record instead of read whole, and the EE from /tf.
#include <bzlib.h>
#include <geometry_msgs/PoseArray.h>
#include <gtest/gtest.h>
#include <ros/serialization.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <cmath>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "bag_reader.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/ros/bag2trials.hpp"

namespace {

namespace fs = std::filesystem;
using intentguide::rosbridge::readBag;

const fs::path kTmp = fs::temp_directory_path() / ("intentguide_test_bag_reader_" + std::to_string(::getpid()));

std::string u32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string field(const std::string& name, const std::string& value) {
  return u32(static_cast<std::uint32_t>(name.size() + 1 + value.size())) + name + "=" + value;
}
std::string op(std::uint8_t code) { return field("op", std::string(1, static_cast<char>(code))); }
std::string record(const std::string& header, const std::string& data) {
  return u32(static_cast<std::uint32_t>(header.size())) + header + u32(static_cast<std::uint32_t>(data.size())) + data;
}
std::string connection(std::uint32_t id, const std::string& topic, const std::string& type) {
  return record(op(0x07) + field("conn", u32(id)) + field("topic", topic),
                field("topic", topic) + field("type", type) + field("md5sum", "0123456789abcdef0123456789abcdef"));
}
std::string message(std::uint32_t conn, std::uint32_t sec, std::uint32_t nsec, const std::string& payload) {
  return record(op(0x02) + field("conn", u32(conn)) + field("time", u32(sec) + u32(nsec)), payload);
}
// A bag header record (op 3) padded as rosbag pads it, a connection and message at the top
// level, and a chunk holding a second connection and two messages.
std::string smallBag() {
  std::string chunk = connection(1, "/other", "std_msgs/String") + message(1, 1, 500000000, "other") + message(0, 2, 0, "ee-2");
  return "#ROSBAG V2.0\n" + record(op(0x03) + field("index_pos", std::string(8, '\0')), std::string(64, ' ')) +
         connection(0, "/ee", "geometry_msgs/PoseStamped") + message(0, 1, 0, "ee-1") +
         record(op(0x05) + field("compression", "none") + field("size", u32(static_cast<std::uint32_t>(chunk.size()))), chunk);
}
void write(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}
std::string refusal(const fs::path& p) {
  try {
    (void)readBag(p.string(), {});
  } catch (const intentguide::InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Ros1Bag, ReadsTopLevelAndChunkedMessagesInTimeOrderAndFiltersTopics) {
  const fs::path p = kTmp / "small.bag";
  write(p, smallBag());
  const auto ee = readBag(p.string(), {"/ee"});
  ASSERT_EQ(ee.size(), 2u);
  EXPECT_DOUBLE_EQ(ee[0].time, 1.0);
  EXPECT_DOUBLE_EQ(ee[1].time, 2.0);
  EXPECT_EQ(std::string(ee[0].data.begin(), ee[0].data.end()), "ee-1");
  EXPECT_EQ(std::string(ee[1].data.begin(), ee[1].data.end()), "ee-2");
  EXPECT_EQ(ee[0].type, "geometry_msgs/PoseStamped");
  EXPECT_EQ(ee[1].index, 3u);  // the third message in the bag
  const auto all = readBag(p.string(), {});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[1].topic, "/other");
  EXPECT_DOUBLE_EQ(all[1].time, 1.5);
  fs::remove_all(kTmp);
}

TEST(Ros1Bag, ATruncatedBagIsRefusedAtTheRecordThatRunsPastTheEnd) {
  const std::string bag = smallBag();
  const fs::path p = kTmp / "cut.bag";
  write(p, bag.substr(0, bag.size() - 3));  // the chunk's data is 3 bytes short
  const std::string why = refusal(p);
  EXPECT_NE(why.find("runs past the end (not a ROS bag 2.0, or truncated)"), std::string::npos) << why;
  EXPECT_NE(why.find(p.string() + ": byte "), std::string::npos) << why;
  write(p, "#ROSBAG V2.0\n" + u32(1 << 30));  // a header length larger than the file
  EXPECT_NE(refusal(p).find("byte 13: record of 1073741824 bytes runs past the end"), std::string::npos) << refusal(p);
  write(p, "#ROSBAG V1.2\n");
  EXPECT_NE(refusal(p).find("not a ROS bag 2.0"), std::string::npos) << refusal(p);
  fs::remove_all(kTmp);
}

std::string chunkOf(const std::string& compression, const std::string& data, std::uint32_t stated) {
  return record(op(0x05) + field("compression", compression) + field("size", u32(stated)), data);
}
std::string bz2(const std::string& raw) {
  std::string out(raw.size() + raw.size() / 100 + 600, '\0');
  auto n = static_cast<unsigned>(out.size());
  EXPECT_EQ(BZ2_bzBuffToBuffCompress(out.data(), &n, const_cast<char*>(raw.data()), static_cast<unsigned>(raw.size()), 9, 0, 0),
            BZ_OK);
  out.resize(n);
  return out;
}

// Compressed chunks: a bz2 chunk (compressed here by libbz2) is read; chunks whose stated size
// is not what they hold are refused, and a stated size no compressed byte could yield is refused
// before anything of that size is allocated (a 100-byte chunk claiming 2 GB).
TEST(Ros1Bag, CompressedChunksAreReadAndTheirStatedSizesChecked) {
  std::string payload(100000, 'x');  // compresses ~1000:1, in several of the reader's steps
  const std::string inner = connection(0, "/ee", "geometry_msgs/PoseStamped") + message(0, 4, 0, payload);
  const std::string packed = bz2(inner);
  ASSERT_LT(packed.size(), 1000u);
  const auto n = static_cast<std::uint32_t>(inner.size());
  const fs::path p = kTmp / "bz2.bag";
  write(p, "#ROSBAG V2.0\n" + chunkOf("bz2", packed, n));
  const auto ee = readBag(p.string(), {"/ee"});
  ASSERT_EQ(ee.size(), 1u);
  EXPECT_EQ(ee[0].data.size(), payload.size());
  EXPECT_DOUBLE_EQ(ee[0].time, 4.0);
  for (std::uint32_t lie : {n - 1, n + 1, 2'000'000'000u}) {
    write(p, "#ROSBAG V2.0\n" + chunkOf("bz2", packed, lie));
    EXPECT_NE(refusal(p).find(": byte 13: bz2 chunk does not decompress to its stated size"), std::string::npos) << refusal(p);
  }
  write(p, "#ROSBAG V2.0\n" + chunkOf("bz2", packed.substr(0, packed.size() / 2), n));  // the stream cut short
  EXPECT_NE(refusal(p).find("bz2 chunk does not decompress to its stated size"), std::string::npos) << refusal(p);
  write(p, "#ROSBAG V2.0\n" + chunkOf("lz4", std::string(100, '\x11'), 2'000'000'000u));
  EXPECT_NE(refusal(p).find("lz4 chunk of 100 bytes cannot hold the 2000000000 it states"), std::string::npos) << refusal(p);
  write(p, "#ROSBAG V2.0\n" + chunkOf("zstd", packed, n));
  EXPECT_NE(refusal(p).find("unknown chunk compression 'zstd'"), std::string::npos) << refusal(p);
  fs::remove_all(kTmp);
}

// A bag over 2 GiB (sparse here: the index record's 2.2 GB of data is a hole) is read record by
// record: the message after the big record is found, the big record is skipped unread (the
// whole-file reader this replaces refused files over 2 GiB). A chunk that large is refused.
TEST(Ros1Bag, BagsLargerThanTwoGibAreStreamedAndHugeChunksRefused) {
  constexpr std::uint32_t kBig = 2'200'000'000u;
  const fs::path p = kTmp / "large.bag";
  auto sparse = [&](std::uint8_t code, const std::string& after) {
    fs::create_directories(kTmp);
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << smallBag() << u32(static_cast<std::uint32_t>(op(code).size() + field("ver", u32(1)).size())) << op(code)
        << field("ver", u32(1)) << u32(kBig);
    out.seekp(static_cast<std::streamoff>(kBig), std::ios::cur);  // the hole: the record's data
    out << after;
  };
  sparse(0x04, message(0, 3, 0, "ee-3"));  // index data: of no use, skipped
  ASSERT_GT(fs::file_size(p), std::uintmax_t{2} << 30);
  const auto ee = readBag(p.string(), {"/ee"});
  ASSERT_EQ(ee.size(), 3u);
  EXPECT_DOUBLE_EQ(ee[2].time, 3.0);
  EXPECT_EQ(std::string(ee[2].data.begin(), ee[2].data.end()), "ee-3");
  sparse(0x05, message(0, 3, 0, "ee-3"));  // a chunk of 2.2 GB: it would have to be held whole
  EXPECT_NE(refusal(p).find("record larger than 2 GiB"), std::string::npos) << refusal(p);
  fs::remove_all(kTmp);
}

// bag2trials with --ee-frame on a ROS 1 bag: the EE is tool0's pose in the world frame,
// composed from /tf_static (world -> base, yawed 90° and offset) and /tf (base -> tool0, with
// ROS 1's leading '/' on the parent), messages serialized by roscpp; no clutch topic, so the
// whole bag is one trial.
template <class M>
std::string serialized(const M& m) {
  std::string bytes(ros::serialization::serializationLength(m), '\0');
  ros::serialization::OStream s(reinterpret_cast<std::uint8_t*>(bytes.data()), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(s, m);
  return bytes;
}
geometry_msgs::TransformStamped edge(double t, const std::string& parent, const std::string& child, double x, double yaw) {
  geometry_msgs::TransformStamped e;
  e.header.stamp = ros::Time(t);
  e.header.frame_id = parent;
  e.child_frame_id = child;
  e.transform.translation.x = x;
  e.transform.translation.z = 0.4;
  e.transform.rotation.z = std::sin(yaw / 2);
  e.transform.rotation.w = std::cos(yaw / 2);
  return e;
}

TEST(Ros1Bag2Trials, TheEeFrameIsReadFromTfThroughTheStaticBase) {
  std::string bag = "#ROSBAG V2.0\n" + connection(0, "/tf_static", "tf2_msgs/TFMessage") +
                    connection(1, "/tf", "tf2_msgs/TFMessage") + connection(2, "/intentguide/objects", "geometry_msgs/PoseArray");
  geometry_msgs::PoseArray objects;
  objects.poses.resize(2);
  objects.poses[0].position.x = 0.6;
  objects.poses[1].position.y = 0.6;
  objects.poses[0].orientation.w = objects.poses[1].orientation.w = 1.0;
  bag += message(2, 10, 0, serialized(objects));
  tf2_msgs::TFMessage base;
  base.transforms.push_back(edge(0.0, "world", "base", 0.3, M_PI / 2));
  base.transforms.back().transform.translation.z = 0.0;
  bag += message(0, 10, 0, serialized(base));
  for (std::uint32_t i = 0; i < 60; ++i) {
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(edge(10.0 + 0.01 * i, "/base", "tool0", 0.002 * i, 0.0));
    bag += message(1, 10, 10'000'000 * i, serialized(tf));
  }
  const fs::path p = kTmp / "tf.bag";
  write(p, bag);
  intentguide::rosbridge::BagOptions o;
  o.ee_frame = "tool0";
  const auto trials = intentguide::rosbridge::bagToTrials(p.string(), o);
  ASSERT_EQ(trials.size(), 1u);
  const auto& t = trials[0];
  ASSERT_EQ(t.rows(), 60u);
  EXPECT_NEAR(t.t.back(), 0.59, 1e-6);
  // base is yawed 90°: its (x, 0) is the world's (0, x), plus the base's 0.3 in x.
  for (std::size_t i : {std::size_t{0}, std::size_t{59}})
    EXPECT_NEAR((t.ee_position[i] - Eigen::Vector3d(0.3, 0.002 * static_cast<double>(i), 0.4)).norm(), 0.0, 1e-9) << i;
  // A frame under two parents is refused, naming the bag, the message and the topic.
  tf2_msgs::TFMessage second;
  second.transforms.push_back(edge(11.0, "world", "tool0", 0.0, 0.0));
  write(p, bag + message(1, 11, 0, serialized(second)));
  try {
    (void)intentguide::rosbridge::bagToTrials(p.string(), o);
    FAIL() << "a second parent was accepted";
  } catch (const intentguide::InputError& e) {
    EXPECT_EQ(e.column(), "/tf");
    EXPECT_NE(std::string(e.what()).find("the transform world -> tool0 is refused: the child frame already has another parent"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(kTmp);
}

}  // namespace
