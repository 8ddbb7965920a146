// intentguide_ros2_node over real DDS (Cyclone, loopback): a peer written against Cyclone's C
// API with the same idlc-generated types drives the live node (objects, clutch, handle and EE
// poses in) and checks what comes out: the force at the guidance rate toward the goal, the
// probabilities, the force's bytes as ROS 2's CDR (decoded by the project's golden-tested
// codec), the force at zero within the timeout once the peer's EE stream stops; and that QoS
// mismatches and wrong types are logged. Each test uses its own domain id.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <dds/ddsi/ddsi_serdata.h>

#include "../support/child_process.hpp"
#include "dds.hpp"
#include "geometry_msgs.h"
#include "intentguide/core/error.hpp"
#include "intentguide/core/tf_tree.hpp"
#include "intentguide/ros2/cdr.hpp"
#include "intentguide/ros2/messages.hpp"
#include "params.hpp"
#include "sensor_msgs.h"
#include "std_msgs.h"
#include "tf2_msgs.h"
#include "visualization_msgs.h"

namespace fs = std::filesystem;
namespace r2 = intentguide::ros2;
using Clock = std::chrono::steady_clock;

namespace {

const fs::path kTmp = fs::temp_directory_path() / "intentguide_ros2_node_test";

pid_t spawn(const std::vector<std::string>& args, const std::string& log, int domain) {
  return intentguide::testing::spawn(args, log, {{"ROS_DOMAIN_ID", std::to_string(domain)}});
}
using intentguide::testing::stop;

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::int64_t wallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int domainFor(int offset) { return 100 + (static_cast<int>(::getpid()) * 3 + offset) % 120; }

geometry_msgs_msg_dds__PoseStamped_ pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, char* frame) {
  const std::int64_t ns = wallNs();
  geometry_msgs_msg_dds__PoseStamped_ m{};
  m.header.stamp = {static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000)};
  m.header.frame_id = frame;
  m.pose = {{p.x(), p.y(), p.z()}, {q.x(), q.y(), q.z(), q.w()}};
  return m;
}

// Polls `done` every millisecond for at most `timeout_s`.
template <class F>
bool waitFor(F&& done, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return done();
}

struct Force {
  double t;  ///< receive time, s (steady)
  Eigen::Vector3d f;
};

struct Stopper {
  pid_t pid;
  ~Stopper() { stop(pid); }  // idempotent: a reaped pid is not signalled again
};

bool matched(dds_entity_t writer) {
  dds_publication_matched_status_t s{};
  return dds_get_publication_matched_status(writer, &s) == DDS_RETCODE_OK && s.current_count > 0;
}

// The live tests' scene (world frame): three objects, a reach from `start` toward object 1.
struct ReachScene {
  ReachScene() {
    for (int k = 0; k < 3; ++k) obj_poses[k] = {{objects[k].x(), objects[k].y(), objects[k].z()}, {0, 0, 0, 1}};
    arr.header.frame_id = world.data();
    arr.poses = {3, 3, obj_poses, false};
  }
  ReachScene(const ReachScene&) = delete;  // arr points into obj_poses
  ReachScene& operator=(const ReachScene&) = delete;
  const std::vector<Eigen::Vector3d> objects{{0.6, 0.35, 0.05}, {0.55, -0.25, 0.05}, {0.15, -0.45, 0.05}};
  const int goal = 1;
  std::string world = "world";
  geometry_msgs_msg_dds__Pose_ obj_poses[3]{};
  geometry_msgs_msg_dds__PoseArray_ arr{};
  const Eigen::Vector3d start{0.25, 0.1, 0.4};
  const Eigen::Vector3d dir = (objects[static_cast<std::size_t>(goal)] - start).normalized();
  const Eigen::Quaterniond toward = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir);
};

}  // namespace

TEST(Ros2Node, ForceTowardTheGoalOverDdsAndZeroWhenThePeerStops) {
  fs::create_directories(kTmp);
  const int domain = domainFor(0);
  const fs::path log = kTmp / "live.log";
  const pid_t node = spawn({INTENTGUIDE_ROS2_NODE, "--ros-args", "-p", "intent.method:=fusion"}, log.string(), domain);
  Stopper stopper{node};

  namespace d = intentguide::dds;
  d::Participant peer(static_cast<dds_domainid_t>(domain));
  d::Writer<geometry_msgs_msg_dds__PoseStamped_> handle(peer, geometry_msgs_msg_dds__PoseStamped__desc,
                                                        "/intentguide/handle/pose", d::Qos::ros2Default());
  d::Writer<std_msgs_msg_dds__Bool_> clutch(peer, std_msgs_msg_dds__Bool__desc, "/intentguide/handle/clutch", d::Qos::latched());
  d::Writer<geometry_msgs_msg_dds__PoseStamped_> ee_pub(peer, geometry_msgs_msg_dds__PoseStamped__desc, "/intentguide/ee/pose",
                                                        d::Qos::ros2Default());
  d::Writer<geometry_msgs_msg_dds__PoseArray_> objects_pub(peer, geometry_msgs_msg_dds__PoseArray__desc, "/intentguide/objects",
                                                           d::Qos::ros2Default());
  // The force read as raw CDR (dds_takecdr): the bytes a ROS 2 subscriber gets.
  const dds_entity_t force_topic = d::makeTopic(peer, geometry_msgs_msg_dds__WrenchStamped__desc, "/intentguide/handle/force");
  dds_qos_t* deep = d::makeQos({true, 5000, false});
  const dds_entity_t force_rd = dds_create_reader(peer.id(), force_topic, deep, nullptr);
  dds_delete_qos(deep);
  ASSERT_GT(force_rd, 0);
  d::Reader<std_msgs_msg_dds__Float32MultiArray_> probs_rd(peer, std_msgs_msg_dds__Float32MultiArray__desc,
                                                           "/intentguide/intent/probabilities", d::Qos::ros2Default());
  d::Reader<std_msgs_msg_dds__Int32_> goal_rd(peer, std_msgs_msg_dds__Int32__desc, "/intentguide/intent/goal",
                                              d::Qos::ros2Default());

  std::vector<Force> forces;
  std::vector<double> transit_ms;
  std::size_t encapsulation_ok = 0, frames_ok = 0;
  std::vector<float> probs;
  int goal_seen = -2;
  // Forces are taken by a thread blocked on a waitset, so each is timed when it arrives.
  std::mutex mutex;
  std::atomic<bool> done{false};
  const dds_entity_t ws = dds_create_waitset(peer.id());
  const dds_entity_t rc = dds_create_readcondition(force_rd, DDS_ANY_STATE);
  ASSERT_EQ(dds_waitset_attach(ws, rc, 0), DDS_RETCODE_OK);
  std::thread receiver([&] {
    ddsi_serdata* sd[64];
    dds_sample_info_t info[64];
    while (!done) {
      (void)dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(50));
      for (;;) {
        const dds_return_t n = dds_takecdr(force_rd, sd, 64, info, 0);
        if (n <= 0) break;
        const std::int64_t arrived = wallNs();
        const double now = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
        const std::lock_guard<std::mutex> lock(mutex);
        for (int i = 0; i < n; ++i) {
          if (info[i].valid_data) {
            std::vector<std::uint8_t> bytes(ddsi_serdata_size(sd[i]));
            ddsi_serdata_to_ser(sd[i], 0, bytes.size(), bytes.data());
            encapsulation_ok += bytes.size() >= 4 && bytes[0] == 0 && bytes[1] == 1;  // CDR little endian, as ROS 2
            r2::WrenchStamped w;
            r2::decode(bytes, w);
            frames_ok += w.header.frame_id == "handle";
            transit_ms.push_back(
                1e-6 * static_cast<double>(arrived - (std::int64_t{w.header.stamp.sec} * 1000000000 + w.header.stamp.nanosec)));
            forces.push_back({now, {w.wrench.force.x, w.wrench.force.y, w.wrench.force.z}});
          }
          ddsi_serdata_unref(sd[i]);
        }
      }
    }
  });
  struct Joiner {  // also on a failed ASSERT
    std::atomic<bool>& done;
    std::thread& thread;
    ~Joiner() {
      done = true;
      if (thread.joinable()) thread.join();
    }
  } joiner{done, receiver};
  const auto drain = [&] {
    probs_rd.takeAll(
        [&](const std_msgs_msg_dds__Float32MultiArray_& m) { probs.assign(m.data._buffer, m.data._buffer + m.data._length); });
    goal_rd.takeAll([&](const std_msgs_msg_dds__Int32_& m) { goal_seen = m.data; });
  };
  ASSERT_TRUE(waitFor([&] { return matched(ee_pub.id()) && matched(objects_pub.id()) && matched(clutch.id()); }, 20.0))
      << "the node did not subscribe; log:\n"
      << readFile(log);

  ReachScene scene;
  auto& [objects, goal, world, obj_poses, arr, start, dir, toward] = scene;
  clutch.write(std_msgs_msg_dds__Bool_{true});
  Eigen::Vector3d ee = start;
  {
    const std::lock_guard<std::mutex> lock(mutex);  // counted from here on, as the forces are
    forces.clear();
    transit_ms.clear();
    encapsulation_ok = frames_ok = 0;
  }
  auto next = Clock::now();
  const auto t_start = Clock::now();
  for (int i = 0; i < 600; ++i) {  // 3 s reaching toward object 1 at 8 cm/s, poses at 200 Hz
    ee = start + 0.08 * (i / 200.0) * dir;
    if (i % 10 == 0) objects_pub.write(arr);
    ee_pub.write(pose(ee, toward, world.data()));
    handle.write(pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), world.data()));
    next += std::chrono::milliseconds(5);
    std::this_thread::sleep_until(next);
    drain();
  }
  const double reach_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  drain();
  std::unique_lock<std::mutex> lock(mutex);
  // The force streams at the guidance rate (1 kHz; its rate and largest gap are recorded below,
  // and README "Force stream of the node" measures them). Asserted at half of it: on a shared VM
  // the node, SCHED_FIFO as it is, delivered 76 % of the periods in one run (CPU steal).
  ASSERT_GT(forces.size(), static_cast<std::size_t>(0.5 * 1000 * reach_s)) << "force at the 1 kHz guidance rate; log:\n"
                                                                           << readFile(log);
  EXPECT_EQ(encapsulation_ok, forces.size());
  EXPECT_EQ(frames_ok, forces.size());
  double largest_gap = 0;
  for (std::size_t i = 1; i < forces.size(); ++i) largest_gap = std::max(largest_gap, forces[i].t - forces[i - 1].t);
  const Eigen::Vector3d f = forces.back().f;  // device frame = world (identity R_dr by default)
  EXPECT_GT(f.norm(), 0.5);
  EXPECT_GT(f.normalized().dot((objects[goal] - ee).normalized()), 0.9) << f.transpose();
  for (const auto& fi : forces) EXPECT_LE(fi.f.norm(), 12.0 + 1e-9);
  ASSERT_EQ(probs.size(), objects.size());
  double sum = 0;
  for (float p : probs) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-4);
  EXPECT_EQ(std::max_element(probs.begin(), probs.end()) - probs.begin(), goal);
  EXPECT_EQ(goal_seen, goal);
  std::printf("force over DDS loopback: %zu messages in %.2f s (%.0f Hz), largest receive gap %.2f ms\n", forces.size(), reach_s,
              static_cast<double>(forces.size()) / reach_s, 1e3 * largest_gap);
  RecordProperty("force_rate_hz", std::to_string(static_cast<double>(forces.size()) / reach_s));
  RecordProperty("largest_gap_ms", std::to_string(1e3 * largest_gap));

  // Latency of the force over DDS loopback: from the node stamping it (when it was computed,
  // system clock) to the peer having it (same machine, same clock).
  std::vector<double> lat(transit_ms);
  std::sort(lat.begin(), lat.end());
  ASSERT_FALSE(lat.empty());
  const double median = lat[lat.size() / 2], p99 = lat[lat.size() * 99 / 100];
  std::printf("force compute-to-peer latency over DDS loopback: median %.3f ms, p99 %.3f ms (%zu messages)\n", median, p99,
              lat.size());
  RecordProperty("force_latency_median_ms", std::to_string(median));
  RecordProperty("force_latency_p99_ms", std::to_string(p99));
  EXPECT_LT(median, 5.0);

  // The peer stops its EE stream (as a crashed driver would): zero force within ee_timeout
  // (50 ms) + the ramp, objects still coming.
  forces.clear();
  lock.unlock();
  const double stopped = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  for (int i = 0; i < 60; ++i) {
    if (i % 10 == 0) objects_pub.write(arr);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    drain();
  }
  lock.lock();
  done = true;
  ASSERT_FALSE(forces.empty()) << "the force stream must go on (at zero)";
  double zero_at = -1;
  for (const auto& fi : forces)
    if (zero_at < 0 && fi.f.norm() < 1e-9) zero_at = fi.t;
  ASSERT_GT(zero_at, 0.0) << "the force never reached zero";
  EXPECT_LT(zero_at - stopped, 0.2);
  EXPECT_LT(forces.back().f.norm(), 1e-9);
  std::printf("EE stream stopped: force at zero after %.1f ms\n", 1e3 * (zero_at - stopped));
  lock.unlock();
  stop(node);
  stopper.pid = -1;
  const std::string text = readFile(log);
  EXPECT_NE(text.find("stale EE pose: the handle force ramps to zero"), std::string::npos)
      << text;                                                 // the fault, logged once at its onset
  EXPECT_NE(text.find("force: "), std::string::npos) << text;  // the node's own summary at exit
}

TEST(Ros2Node, QosMismatchWrongTypeAndNoPeerAreLoggedNotFatal) {
  fs::create_directories(kTmp);
  const int domain = domainFor(1);
  const fs::path log = kTmp / "mismatch.log";
  const pid_t node =
      spawn({INTENTGUIDE_ROS2_NODE, "--ros-args", "-p", "intent.method:=fusion", "-p", "duration:=6"}, log.string(), domain);
  namespace d = intentguide::dds;
  d::Participant peer(static_cast<dds_domainid_t>(domain));
  // A best-effort EE publisher: the node's reliable reader refuses it (reliability).
  d::Writer<geometry_msgs_msg_dds__PoseStamped_> ee_be(peer, geometry_msgs_msg_dds__PoseStamped__desc, "/intentguide/ee/pose",
                                                       d::Qos::sensorData());
  // The objects topic with another type (a PoseStamped where a PoseArray is expected).
  d::Writer<geometry_msgs_msg_dds__PoseStamped_> wrong(peer, geometry_msgs_msg_dds__PoseStamped__desc, "/intentguide/objects",
                                                       d::Qos::ros2Default());
  int status = 0;
  const auto t0 = Clock::now();
  while (::waitpid(node, &status, WNOHANG) != node) {
    ASSERT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 30.0) << "the node did not end after duration:=6";
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << readFile(log);
  const std::string text = readFile(log);
  EXPECT_NE(text.find("QoS mismatch: a publisher of rt/intentguide/ee/pose is not matched: its reliability"), std::string::npos)
      << text;
  EXPECT_NE(text.find("wrong type: rt/intentguide/objects is published by a peer as 'geometry_msgs::msg::dds_::PoseStamped_'"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("no publisher of rt/intentguide/handle/pose after 3 s"), std::string::npos) << text;
}

TEST(Ros2Node, BadParametersAreRefusedByName) {
  fs::create_directories(kTmp);
  const fs::path log = kTmp / "badparam.log";
  const fs::path params = kTmp / "params.yaml";
  std::ofstream(params) << "intentguide:\n  ros__parameters:\n    sim: true\n    shaping:\n      max_force_nn: 3.0\n";
  int status = 0;
  const pid_t a = spawn({INTENTGUIDE_ROS2_NODE, "--ros-args", "--params-file", params.string()}, log.string(), domainFor(2));
  ::waitpid(a, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::string text = readFile(log);
  EXPECT_NE(text.find(params.string() + ":5: parameter 'shaping.max_force_nn': unknown parameter"), std::string::npos) << text;
  const pid_t b = spawn({INTENTGUIDE_ROS2_NODE, "-p", "ee_source:=camera"}, log.string(), domainFor(2));
  ::waitpid(b, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  text = readFile(log);
  EXPECT_NE(text.find("parameter 'ee_source': must be topic, joints or tf, found 'camera'"), std::string::npos) << text;
}

// The parser alone: what is refused names the parameter (and the file and line where there is
// one); a device as the parameter file is refused before it is read (it would never end).
TEST(Ros2Params, RefusalsNameTheParameterAndDevicesAreNotRead) {
  namespace p2 = intentguide::ros2node;
  auto refusal = [](const std::vector<std::string>& args) {
    p2::NodeParams out;
    try {
      (void)p2::parseNodeArgs(args, out);
    } catch (const intentguide::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // ee_frame only matters, and is only checked, where the EE comes from tf.
  EXPECT_EQ(refusal({"-p", "ee_frame:=world"}), "accepted");
  EXPECT_NE(refusal({"-p", "ee_source:=tf", "-p", "ee_frame:=world"}).find("'ee_frame': must name a frame other than frame_id"),
            std::string::npos);
  EXPECT_NE(refusal({"--params-file", "/dev/zero"}).find("/dev/zero: is not a regular file"), std::string::npos)
      << refusal({"--params-file", "/dev/zero"});
  fs::create_directories(kTmp);
  const fs::path bad = kTmp / "bad_yaml.yaml";
  std::ofstream(bad) << "intentguide:\n  ros__parameters:\n    sim: [true\n";
  EXPECT_NE(refusal({"--params-file", bad.string()}).find(bad.string() + ":"), std::string::npos);
  // Found by fuzz_ros2_params: a scalar where the node's map belongs threw past the parser.
  const fs::path scalar = kTmp / "scalar_node.yaml";
  std::ofstream(scalar) << "/**:\n  ros__parameters\n";
  EXPECT_NE(refusal({"--params-file", scalar.string()}).find(scalar.string() + ":2: key '/**': expected a ros__parameters: map"),
            std::string::npos)
      << refusal({"--params-file", scalar.string()});
  // Found by fuzz_ros2_params (CI): a robot rate above the guidance rate, a cross-check of two
  // parameters, escaped as std::invalid_argument.
  EXPECT_NE(refusal({"-p", "robot/rate_hz:=5000"}).find("robot_rate: 5000 Hz must be in (0, guidance_rate = 1000 Hz]"),
            std::string::npos)
      << refusal({"-p", "robot/rate_hz:=5000"});
  EXPECT_NE(refusal({"-p", "marker_rate_hz:=fast"}).find("'marker_rate_hz': expected Hz"), std::string::npos)
      << refusal({"-p", "marker_rate_hz:=fast"});
  p2::NodeParams out;
  ASSERT_TRUE(p2::parseNodeArgs({"--ros-args", "-p", "ee_source:=tf", "-p", "shaping/max_force_n:=3.5"}, out));
  EXPECT_EQ(out.ee_source, "tf");
  EXPECT_EQ(out.ee_frame, "tool0");
  EXPECT_DOUBLE_EQ(out.session.runtime.control.shaping.max_force, 3.5);
}

TEST(Ros2Node, TheShippedParameterFileRuns) {
  fs::create_directories(kTmp);
  // Runs the simulated node for 1 s with `args` to its end; its log, after checking it exited 0.
  const auto run = [](std::vector<std::string> args, const std::string& name) {
    args.insert(args.begin(), INTENTGUIDE_ROS2_NODE);
    for (const char* a : {"-p", "duration:=1.0", "-p", "sim:=true"}) args.emplace_back(a);
    const fs::path log = kTmp / name;
    const pid_t pid = spawn(args, log.string(), domainFor(2));
    int status = 0;
    ::waitpid(pid, &status, 0);
    std::string text = readFile(log);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
    return text;
  };
  const std::string text =
      run({"--ros-args", "--params-file", INTENTGUIDE_SOURCE_DIR "/ros2/config/intentguide_ros2.yaml"}, "shipped.log");
  EXPECT_NE(text.find("intent method fusion"), std::string::npos) << text;
  EXPECT_NE(text.find("force: "), std::string::npos) << text;
  // fusion-lstm from a parameter: the node loads the shipped EE-axis model and runs.
  const std::string text2 = run({"--ros-args", "-p", "intent.method:=fusion-lstm"}, "fusion_lstm.log");
  EXPECT_NE(text2.find("intent method fusion-lstm, model "), std::string::npos) << text2;
  EXPECT_NE(text2.find("intent_ee_axis.igm"), std::string::npos) << text2;
  EXPECT_NE(text2.find("force: "), std::string::npos) << text2;
  // A study's baseline drives the node by the registry's name, with no model.
  const std::string text3 = run({"--ros-args", "-p", "intent.method:=hmm"}, "hmm.log");
  EXPECT_NE(text3.find("intent method hmm"), std::string::npos) << text3;
  EXPECT_EQ(text3.find(".igm"), std::string::npos) << "a baseline loads no model: " << text3;
  EXPECT_NE(text3.find("force: "), std::string::npos) << text3;
  // The Robot Trajectron-style baseline runs its own shipped model.
  const std::string text4 = run({"--ros-args", "-p", "intent.method:=trajectron"}, "trajectron.log");
  EXPECT_NE(text4.find("intent method trajectron, model "), std::string::npos) << text4;
  EXPECT_NE(text4.find("trajectron.igm"), std::string::npos) << text4;
  EXPECT_NE(text4.find("force: "), std::string::npos) << text4;
}

// The transform tree alone: a chain through a common ancestor, loops, foreign parents, bad
// numbers and a flood of new frame names are refused, by kind.
TEST(TfTree, ComposesTheChainAndRefusesWhatTf2WouldNot) {
  using intentguide::Pose;
  using Set = intentguide::TfTree::Set;
  intentguide::TfTree tree;
  const Eigen::Quaterniond yaw90(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  ASSERT_EQ(tree.set("world", "base_link", {{0.3, 0.0, 0.0}, yaw90}, 0.0, true), Set::Ok);
  ASSERT_EQ(tree.set("base_link", "tool0", {{0.1, 0.2, 0.3}, Eigen::Quaterniond::Identity()}, 12.5, false), Set::Ok);
  ASSERT_EQ(tree.set("world", "camera", {{0.0, 0.0, 1.0}, Eigen::Quaterniond::Identity()}, 11.0, false), Set::Ok);
  const auto l = tree.lookup("world", "tool0");
  ASSERT_TRUE(l.has_value());
  // base_link is yawed 90°: its (0.1, 0.2) is the world's (-0.2, 0.1), plus the base's 0.3 in x.
  EXPECT_NEAR((l->target_T_source.position - Eigen::Vector3d(0.1, 0.1, 0.3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(l->target_T_source.orientation.angularDistance(yaw90), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(l->stamp, 12.5);
  // Through the common ancestor: tool0 seen from the camera; the older dynamic stamp.
  const auto c = tree.lookup("camera", "tool0");
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR((c->target_T_source.position - Eigen::Vector3d(0.1, 0.1, -0.7)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(c->stamp, 11.0);
  EXPECT_FALSE(tree.lookup("world", "gripper").has_value());
  EXPECT_EQ(tree.describe(12), "base_link <- world, tool0 <- base_link, camera <- world");
  EXPECT_EQ(tree.describe(1), "base_link <- world, ... (2 more)");
  EXPECT_EQ(intentguide::TfTree{}.describe(12), "none");
  ASSERT_EQ(tree.set("map", "odom", Pose{}, 1.0, false), Set::Ok);
  EXPECT_FALSE(tree.lookup("world", "odom").has_value()) << "two trees are not connected";
  // The latest transform of an edge wins.
  ASSERT_EQ(tree.set("base_link", "tool0", {{0.0, 0.0, 0.5}, Eigen::Quaterniond::Identity()}, 13.0, false), Set::Ok);
  EXPECT_NEAR((tree.lookup("world", "tool0")->target_T_source.position - Eigen::Vector3d(0.3, 0.0, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_EQ(tree.set("tool0", "world", Pose{}, 1.0, false), Set::Loop);
  EXPECT_EQ(tree.set("camera", "tool0", Pose{}, 1.0, false), Set::NewParent);
  EXPECT_EQ(tree.set("", "x", Pose{}, 1.0, false), Set::BadName);
  EXPECT_EQ(tree.set("x", "x", Pose{}, 1.0, false), Set::BadName);
  EXPECT_EQ(tree.set("world", "x", {{std::nan(""), 0, 0}, Eigen::Quaterniond::Identity()}, 1.0, false), Set::NotFinite);
  EXPECT_EQ(tree.set("world", "x", {{0, 0, 0}, Eigen::Quaterniond(2, 0, 0, 0)}, 1.0, false), Set::NotFinite);
  EXPECT_EQ(tree.set("world", "x", {{2e6, 0, 0}, Eigen::Quaterniond::Identity()}, 1.0, false), Set::NotFinite);
  std::size_t refused = 0;
  for (int i = 0; i < 1000; ++i) refused += tree.set("world", "flood_" + std::to_string(i), Pose{}, 1.0, false) == Set::Full;
  EXPECT_EQ(tree.frames(), intentguide::TfTree::kMaxFrames);
  EXPECT_GT(refused, 700u);
  EXPECT_TRUE(tree.lookup("world", "tool0").has_value()) << "the frames known before the flood still resolve";
}

// ee_source tf over DDS: the peer publishes the base on /tf_static (transient local, yawed 90°
// and offset, as a robot description's static broadcaster would) and the tool on /tf in the
// base's frame; the node composes them and predicts the goal the world-frame reach heads for
// (read in the base's frame, the same numbers would head elsewhere).
TEST(Ros2Node, TheEePoseFromTfDrivesThePredictionAndTheMarkers) {
  fs::create_directories(kTmp);
  const int domain = domainFor(3);
  const fs::path log = kTmp / "tf.log";
  const pid_t node =
      spawn({INTENTGUIDE_ROS2_NODE, "--ros-args", "-p", "ee_source:=tf", "-p", "ee_frame:=tool0"}, log.string(), domain);
  Stopper stopper{node};
  namespace d = intentguide::dds;
  d::Participant peer(static_cast<dds_domainid_t>(domain));
  d::Writer<std_msgs_msg_dds__Bool_> clutch(peer, std_msgs_msg_dds__Bool__desc, "/intentguide/handle/clutch", d::Qos::latched());
  d::Writer<geometry_msgs_msg_dds__PoseStamped_> handle(peer, geometry_msgs_msg_dds__PoseStamped__desc,
                                                        "/intentguide/handle/pose", d::Qos::ros2Default());
  d::Writer<geometry_msgs_msg_dds__PoseArray_> objects_pub(peer, geometry_msgs_msg_dds__PoseArray__desc, "/intentguide/objects",
                                                           d::Qos::ros2Default());
  d::Writer<tf2_msgs_msg_dds__TFMessage_> tf(peer, tf2_msgs_msg_dds__TFMessage__desc, "/tf", d::Qos{true, 100, false});
  d::Writer<tf2_msgs_msg_dds__TFMessage_> tf_static(peer, tf2_msgs_msg_dds__TFMessage__desc, "/tf_static", d::Qos{true, 1, true});
  d::Reader<std_msgs_msg_dds__Float32MultiArray_> probs_rd(peer, std_msgs_msg_dds__Float32MultiArray__desc,
                                                           "/intentguide/intent/probabilities", d::Qos::ros2Default());
  d::Reader<visualization_msgs_msg_dds__MarkerArray_> markers_rd(peer, visualization_msgs_msg_dds__MarkerArray__desc,
                                                                 "/intentguide/markers", d::Qos::ros2Default());
  ASSERT_TRUE(waitFor([&] { return matched(tf.id()) && matched(objects_pub.id()) && matched(clutch.id()); }, 20.0))
      << "the node did not subscribe to /tf; log:\n"
      << readFile(log);

  const Eigen::Vector3d base_in_world(0.3, -0.1, 0.0);
  const Eigen::Quaterniond base_yaw(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  std::string world = "world", base = "base_link", tool = "tool0";
  const auto stamped = [](std::int64_t ns, char* parent, char* child, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    geometry_msgs_msg_dds__TransformStamped_ t{};
    t.header.stamp = {static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000)};
    t.header.frame_id = parent;
    t.child_frame_id = child;
    t.transform = {{p.x(), p.y(), p.z()}, {q.x(), q.y(), q.z(), q.w()}};
    return t;
  };
  geometry_msgs_msg_dds__TransformStamped_ static_tr = stamped(wallNs(), world.data(), base.data(), base_in_world, base_yaw);
  tf2_msgs_msg_dds__TFMessage_ static_msg{};
  static_msg.transforms = {1, 1, &static_tr, false};
  tf_static.write(static_msg);

  const ReachScene scene;
  const auto& [objects, goal, scene_world, obj_poses, arr, start, dir, toward] = scene;
  clutch.write(std_msgs_msg_dds__Bool_{true});
  // The tool's pose in the base's frame: base_T_tool = (world_T_base)^-1 * world_T_tool.
  const intentguide::Pose world_T_base{base_in_world, base_yaw};
  std::vector<float> probs;
  // The last marker array, copied out of the loan: (ns, id, type, colour r/g, text, arrow).
  struct Seen {
    std::string ns, text;
    int id, type;
    float r, g;
    std::vector<Eigen::Vector3d> points;
  };
  std::vector<Seen> markers;
  int marker_arrays = 0;
  Eigen::Vector3d ee_sent = Eigen::Vector3d::Zero();
  auto next = Clock::now();
  for (int i = 0; i < 500; ++i) {  // 2.5 s toward object 1 at 8 cm/s, tf at 200 Hz
    const intentguide::Pose world_T_tool{start + 0.08 * (i / 200.0) * dir, toward};
    const intentguide::Pose base_T_tool = world_T_base.inverse() * world_T_tool;
    geometry_msgs_msg_dds__TransformStamped_ tr =
        stamped(wallNs(), base.data(), tool.data(), base_T_tool.position, base_T_tool.orientation);
    tf2_msgs_msg_dds__TFMessage_ msg{};
    msg.transforms = {1, 1, &tr, false};
    tf.write(msg);
    if (i % 10 == 0) objects_pub.write(arr);
    handle.write(pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), world.data()));
    next += std::chrono::milliseconds(5);
    std::this_thread::sleep_until(next);
    probs_rd.takeAll(
        [&](const std_msgs_msg_dds__Float32MultiArray_& m) { probs.assign(m.data._buffer, m.data._buffer + m.data._length); });
    markers_rd.takeAll([&](const visualization_msgs_msg_dds__MarkerArray_& a) {
      ++marker_arrays;
      markers.clear();
      for (std::uint32_t k = 0; k < a.markers._length; ++k) {
        const auto& mk = a.markers._buffer[k];
        Seen seen{mk.ns, mk.text, mk.id, mk.type, mk.color.r, mk.color.g, {}};
        for (std::uint32_t j = 0; j < mk.points._length; ++j)
          seen.points.emplace_back(mk.points._buffer[j].x, mk.points._buffer[j].y, mk.points._buffer[j].z);
        markers.push_back(seen);
      }
    });
    ee_sent = start + 0.08 * (i / 200.0) * dir;
  }
  stop(node);
  stopper.pid = -1;
  const std::string text = readFile(log);
  ASSERT_EQ(probs.size(), objects.size()) << text;
  EXPECT_EQ(std::max_element(probs.begin(), probs.end()) - probs.begin(), goal) << text;
  EXPECT_GT(probs[goal], 0.5f) << text;
  const auto resolved = text.find("EE from tf: tool0 in world (3 frames known)");
  ASSERT_NE(resolved, std::string::npos) << text;
  // Before the first transform arrives the node may say the EE is stale (it comes up before the
  // peer's writers match), and the transform that resolves it may already be older than
  // ee_timeout (50 ms) when it is read (discovery on a loaded machine: seen once in a fresh
  // clone's test run, 23 ms after resolving); from 0.1 s after that the stream must keep it fresh.
  const auto stamp = [&](std::size_t pos) {  // a log line's "[LEVEL] [seconds]" stamp
    const std::size_t line = text.rfind('\n', pos) + 1, open = text.find("] [", line);
    return open < pos ? std::stod(text.substr(open + 3, text.find(']', open + 3) - open - 3)) : -1.0;
  };
  for (std::size_t at = text.find("stale EE pose", resolved); at != std::string::npos; at = text.find("stale EE pose", at + 1))
    EXPECT_LT(stamp(at), stamp(resolved) + 0.1) << "the tf stream kept the EE fresh:\n" << text;
  // ~/markers at 10 Hz: per object a cube (greener the likelier) and its probability, and the
  // force arrow from the EE toward the goal.
  EXPECT_GE(marker_arrays, 10) << "about 25 in 2.5 s";
  ASSERT_EQ(markers.size(), 2 * objects.size() + 1);
  int greenest = -1;
  float green = -1.0F;
  for (const auto& mk : markers) {
    if (mk.ns == "objects" && mk.type == 1 && mk.g > green) green = mk.g, greenest = mk.id;
    if (mk.ns == "probabilities") {
      EXPECT_EQ(mk.type, 9);
      EXPECT_EQ(mk.text.rfind(std::to_string(mk.id) + ": ", 0), 0u) << mk.text;
    }
  }
  EXPECT_EQ(greenest, goal);
  const auto arrow = std::find_if(markers.begin(), markers.end(), [](const Seen& mk) { return mk.ns == "force"; });
  ASSERT_NE(arrow, markers.end());
  EXPECT_EQ(arrow->type, 0);
  ASSERT_EQ(arrow->points.size(), 2u);
  EXPECT_LT((arrow->points[0] - ee_sent).norm(), 0.03) << "the arrow starts at the EE (world frame, through tf)";
  EXPECT_GT((arrow->points[1] - arrow->points[0]).normalized().dot((objects[goal] - ee_sent).normalized()), 0.9);
}
