// Integration tests of intentguide_node against a real ROS master: bounded force toward the
// right object, probabilities summing to 1, markers, the force falling to zero when the EE
// stream stops; and a simulated run recorded with `rosbag record`, turned into trials by
// `intentguide bag2trials` and read by `intentguide evaluate`.
// A master at $ROS_MASTER_URI is used when one answers (CI starts one); otherwise the test
// starts its own roscore on a free loopback port and stops it by its PID.
#include <arpa/inet.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <ros/ros.h>
#include <signal.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float32MultiArray.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <thread>

#include "../support/child_process.hpp"

namespace fs = std::filesystem;

namespace {

pid_t g_roscore = -1;

bool portOpen(int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

using intentguide::testing::spawn;
using intentguide::testing::stop;

int runCli(const std::string& args, std::string& output) {
  const std::string cmd = std::string(INTENTGUIDE_CLI) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  output.clear();
  while (pipe && std::fgets(buf.data(), buf.size(), pipe)) output += buf.data();
  const int status = pipe ? ::pclose(pipe) : -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

template <class Pub>
bool waitForSubscriber(const Pub& pub, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (pub.getNumSubscribers() == 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return pub.getNumSubscribers() > 0;
}

geometry_msgs::PoseStamped pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  geometry_msgs::PoseStamped m;
  m.header.stamp = ros::Time::now();
  m.header.frame_id = "world";
  m.pose.position.x = p.x();
  m.pose.position.y = p.y();
  m.pose.position.z = p.z();
  m.pose.orientation.w = q.w();
  m.pose.orientation.x = q.x();
  m.pose.orientation.y = q.y();
  m.pose.orientation.z = q.z();
  return m;
}

const fs::path kTmp = fs::temp_directory_path() / ("intentguide_ros_" + std::to_string(::getpid()));

}  // namespace

TEST(RosNode, ForceTowardTheGoalProbabilitiesMarkersAndTimeout) {
  const pid_t node = spawn({INTENTGUIDE_NODE, "__name:=ig_live"}, (kTmp / "live.log").string());
  ros::NodeHandle nh;
  auto handle_pub = nh.advertise<geometry_msgs::PoseStamped>("/ig_live/handle/pose", 10);
  auto clutch_pub = nh.advertise<std_msgs::Bool>("/ig_live/handle/clutch", 1, true);
  auto ee_pub = nh.advertise<geometry_msgs::PoseStamped>("/ig_live/ee/pose", 10);
  auto objects_pub = nh.advertise<geometry_msgs::PoseArray>("/ig_live/objects", 1);
  std::mutex m;
  std::vector<std::pair<double, Eigen::Vector3d>> forces;
  std::vector<float> probs;
  std::size_t object_markers = 0, force_markers = 0;
  auto fsub = nh.subscribe<geometry_msgs::WrenchStamped>(
      "/ig_live/handle/force", 2000, [&](const geometry_msgs::WrenchStamped::ConstPtr& w) {
        std::lock_guard<std::mutex> lock(m);
        forces.emplace_back(ros::WallTime::now().toSec(),
                            Eigen::Vector3d(w->wrench.force.x, w->wrench.force.y, w->wrench.force.z));
      });
  auto psub = nh.subscribe<std_msgs::Float32MultiArray>("/ig_live/intent/probabilities", 10,
                                                        [&](const std_msgs::Float32MultiArray::ConstPtr& p) {
                                                          std::lock_guard<std::mutex> lock(m);
                                                          probs = p->data;
                                                        });
  auto msub = nh.subscribe<visualization_msgs::MarkerArray>("/ig_live/markers", 10,
                                                            [&](const visualization_msgs::MarkerArray::ConstPtr& a) {
                                                              std::lock_guard<std::mutex> lock(m);
                                                              for (const auto& mk : a->markers) {
                                                                object_markers += mk.ns == "objects";
                                                                force_markers += mk.ns == "force";
                                                              }
                                                            });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(waitForSubscriber(ee_pub, 20.0)) << "the node did not subscribe; log in " << (kTmp / "live.log");
  ASSERT_TRUE(waitForSubscriber(objects_pub, 5.0));

  const std::vector<Eigen::Vector3d> objects{{0.6, 0.35, 0.05}, {0.55, -0.25, 0.05}, {0.15, -0.45, 0.05}};
  const int goal = 1;
  geometry_msgs::PoseArray arr;
  for (const auto& o : objects) arr.poses.push_back(pose(o, Eigen::Quaterniond::Identity()).pose);
  std_msgs::Bool on;
  on.data = true;
  clutch_pub.publish(on);
  const Eigen::Vector3d start(0.25, 0.1, 0.4);
  const Eigen::Vector3d dir = (objects[goal] - start).normalized();
  const Eigen::Quaterniond toward = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir);
  ros::WallRate rate(200);
  Eigen::Vector3d ee = start;
  for (int i = 0; i < 600; ++i) {  // 3 s reaching toward object 1 at 8 cm/s
    ee = start + 0.08 * (i / 200.0) * dir;
    arr.header.stamp = ros::Time::now();
    if (i % 10 == 0) objects_pub.publish(arr);
    ee_pub.publish(pose(ee, toward));
    handle_pub.publish(pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()));
    rate.sleep();
  }
  {
    std::lock_guard<std::mutex> lock(m);
    ASSERT_GT(forces.size(), 1000u) << "force published at the guidance rate";
    const Eigen::Vector3d f = forces.back().second;  // device frame = world (identity R_dr by default)
    EXPECT_GT(f.norm(), 0.5);
    EXPECT_GT(f.normalized().dot((objects[goal] - ee).normalized()), 0.9) << f.transpose();
    for (const auto& [t, fi] : forces) EXPECT_LE(fi.norm(), 12.0 + 1e-9);
    ASSERT_EQ(probs.size(), objects.size());
    double sum = 0;
    for (float p : probs) sum += p;
    EXPECT_NEAR(sum, 1.0, 1e-4);
    EXPECT_EQ(std::max_element(probs.begin(), probs.end()) - probs.begin(), goal);
    EXPECT_GT(object_markers, 0u);
    EXPECT_GT(force_markers, 0u);
    forces.clear();
  }
  // The EE stream stops: the force ramps to zero within ee_timeout (50 ms) + the ramp (10 ms).
  const double stopped = ros::WallTime::now().toSec();
  for (int i = 0; i < 100; ++i) {  // objects keep coming
    if (i % 10 == 0) {
      arr.header.stamp = ros::Time::now();
      objects_pub.publish(arr);
    }
    rate.sleep();
  }
  {
    std::lock_guard<std::mutex> lock(m);
    ASSERT_FALSE(forces.empty());
    double zero_at = -1;
    for (std::size_t i = 0; i < forces.size(); ++i) {
      if (i > 0) {
        EXPECT_LE((forces[i].second - forces[i - 1].second).norm(), 1500.0 * 0.0011 + 1e-9) << "slew limit";
      }
      if (zero_at < 0 && forces[i].second.norm() < 1e-9) zero_at = forces[i].first;
    }
    ASSERT_GT(zero_at, 0.0) << "the force never reached zero";
    EXPECT_LT(zero_at - stopped, 0.2);
    EXPECT_LT(forces.back().second.norm(), 1e-9);
  }
  spinner.stop();
  stop(node);
}

// A study's baseline by the registry's name as a ROS parameter: the Robot Trajectron-style
// one loads its shipped model and guides the simulated handle.
TEST(RosNode, TrajectronBaselineRunsItsShippedModel) {
  const fs::path dir = kTmp / "trajectron";
  fs::create_directories(dir);
  const fs::path log = dir / "node.log";
  const pid_t node =
      spawn({INTENTGUIDE_NODE, "__name:=ig_tj", "_sim:=true", "_sim_seed:=4", "_intent/method:=trajectron"}, log.string());
  ros::NodeHandle nh;
  std::atomic<double> max_force{0.0};
  std::atomic<int> forces{0};
  auto fsub = nh.subscribe<geometry_msgs::WrenchStamped>(
      "/ig_tj/handle/force", 5000, [&](const geometry_msgs::WrenchStamped::ConstPtr& w) {
        ++forces;
        const double f = std::hypot(w->wrench.force.x, w->wrench.force.y, w->wrench.force.z);
        if (f > max_force) max_force = f;
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until && !(forces > 2000 && max_force > 0.05))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  spinner.stop();
  stop(node);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("intent method trajectron, model "), std::string::npos) << text;
  EXPECT_NE(text.find("trajectron.igm"), std::string::npos) << text;
  EXPECT_GT(forces.load(), 2000) << text;
  EXPECT_GT(max_force.load(), 0.05) << "the baseline guided the simulated handle: " << text;
}

TEST(RosNode, SimulatedRunRecordedToABagBecomesTrialsThatEvaluateReads) {
  const fs::path dir = kTmp / "sim";
  fs::create_directories(dir);
  // A session parameter from the table as a ROS parameter: ~shaping/max_force_n.
  const pid_t node = spawn({INTENTGUIDE_NODE, "__name:=ig_sim", "_sim:=true", "_sim_seed:=3", "_shaping/max_force_n:=8.0"},
                           (dir / "node.log").string());
  ros::NodeHandle nh;
  std::size_t forces = 0;
  double max_force = 0, first_stamp = -1, last_stamp = -1, max_gap = 0;
  long gaps_over_2ms = 0;
  // Judged by the messages' header stamps, so the subscriber's own delays do not count.
  auto fsub = nh.subscribe<geometry_msgs::WrenchStamped>(
      "/ig_sim/handle/force", 5000, [&](const geometry_msgs::WrenchStamped::ConstPtr& w) {
        ++forces;
        max_force = std::max(max_force, std::hypot(w->wrench.force.x, w->wrench.force.y, w->wrench.force.z));
        const double s = w->header.stamp.toSec();
        if (first_stamp < 0) first_stamp = s;
        if (last_stamp >= 0) {
          max_gap = std::max(max_gap, s - last_stamp);
          gaps_over_2ms += s - last_stamp > 2e-3 ? 1 : 0;
        }
        last_stamp = s;
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const std::string bag = (dir / "run.bag").string();
  const pid_t rec = spawn({"rosbag", "record", "-O", bag, "/ig_sim/ee/pose", "/ig_sim/objects", "/ig_sim/handle/clutch",
                           "/ig_sim/sim/goal", "/ig_sim/handle/force"},
                          (dir / "record.log").string());
  const char* seconds = std::getenv("INTENTGUIDE_SIM_SECONDS");  // 60 for the closing note's figure
  std::this_thread::sleep_for(std::chrono::seconds(seconds ? std::atoi(seconds) : 9));
  stop(rec, SIGINT);  // rosbag closes the bag on SIGINT
  spinner.stop();
  stop(node);
  EXPECT_GT(forces, 1000u);
  const double rate = static_cast<double>(forces - 1) / (last_stamp - first_stamp);
  std::printf("sim force stream: %zu messages, %.0f per s, largest gap %.2f ms, %ld gaps over 2 ms (header stamps)\n", forces,
              rate, 1e3 * max_gap, gaps_over_2ms);
  // The prediction runs on its own thread and the loop does no I/O: the 1 kHz force never
  // waits for them (it used to stop for 216 ms while the LSTM ran inside the force timer).
  // The bound leaves room for this shared VM's own stalls (up to ~0.1 s seen, README).
  EXPECT_LT(max_gap, 0.2) << "a gap a haptic device would drop out on";
  EXPECT_GT(rate, 800.0);
  EXPECT_LE(max_force, 8.0 + 1e-9) << "~shaping/max_force_n not applied";
  EXPECT_GT(max_force, 1.0) << "the simulated operator was guided";
  ASSERT_TRUE(fs::exists(bag)) << "rosbag record left no bag; see " << (dir / "record.log");

  std::string out;
  const std::string topics =
      " --ee-topic /ig_sim/ee/pose --objects-topic /ig_sim/objects --clutch-topic /ig_sim/handle/clutch "
      "--goal-topic /ig_sim/sim/goal";
  ASSERT_EQ(runCli("bag2trials " + bag + " --out " + (dir / "trials").string() + topics, out), 0) << out;
  EXPECT_NE(out.find("goal topic /ig_sim/sim/goal"), std::string::npos) << out;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "trials")) files += e.path().extension() == ".csv";
  EXPECT_GE(files, 1u) << out;
  ASSERT_EQ(runCli("check " + (dir / "trials").string() + "/*.csv", out), 0) << out;
  ASSERT_EQ(runCli("evaluate --trials " + (dir / "trials").string() + " --json", out), 0) << out;
  EXPECT_NE(out.find("\"lstm\""), std::string::npos) << out;
  // Nothing the user had is overwritten: a second conversion into the same folder refuses.
  EXPECT_NE(runCli("bag2trials " + bag + " --out " + (dir / "trials").string() + topics, out), 0);
  EXPECT_NE(out.find("exists"), std::string::npos) << out;

  std::ofstream(dir / "not.bag") << "hello";
  EXPECT_NE(runCli("bag2trials " + (dir / "not.bag").string() + " --out " + (dir / "x").string(), out), 0);
  EXPECT_NE(out.find("not a ROS bag 2.0"), std::string::npos) << out;
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  fs::create_directories(kTmp);
  const char* uri = std::getenv("ROS_MASTER_URI");
  int port = 0;
  if (uri && std::sscanf(uri, "http://%*[^:]:%d", &port) == 1 && portOpen(port)) {
    std::printf("using the ROS master at %s\n", uri);
  } else {
    port = 20000 + ::getpid() % 20000;
    const std::string u = "http://127.0.0.1:" + std::to_string(port);
    ::setenv("ROS_MASTER_URI", u.c_str(), 1);
    g_roscore = spawn({"roscore", "-p", std::to_string(port)}, (kTmp / "roscore.log").string());
    for (int i = 0; i < 300 && !portOpen(port); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::printf("started roscore (pid %d) at %s\n", g_roscore, u.c_str());
  }
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::setenv("ROS_HOME", kTmp.c_str(), 1);
  ros::init(argc, argv, "intentguide_test", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  for (int i = 0; i < 200 && !ros::master::check(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (!ros::master::check()) {
    std::fprintf(stderr, "no ROS master answered at %s\n", std::getenv("ROS_MASTER_URI"));
    stop(g_roscore);
    return 1;
  }
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  stop(g_roscore);
  if (rc == 0) fs::remove_all(kTmp);
  return rc;
}
