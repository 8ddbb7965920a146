// ROS 2 bags (.db3) -> trials: a bag written here with rosbag2's schema and the project's CDR
// (whose bytes test_cdr.cpp checks against real ROS 2), read back by ros2::bagToTrials.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "intentguide/core/error.hpp"
#include "intentguide/ros2/bag.hpp"
#include "intentguide/ros2/cdr.hpp"
#include "intentguide/ros2/messages.hpp"

namespace r2 = intentguide::ros2;
namespace fs = std::filesystem;
namespace {

class BagWriter {
 public:
  explicit BagWriter(const fs::path& file) {
    fs::remove(file);
    EXPECT_EQ(sqlite3_open(file.c_str(), &db_), SQLITE_OK);
    exec(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
        "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)");
    exec(
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data BLOB NOT "
        "NULL)");
  }
  ~BagWriter() { sqlite3_close(db_); }
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  void topic(int id, const std::string& name, const std::string& type) {
    exec("INSERT INTO topics VALUES(" + std::to_string(id) + ", '" + name + "', '" + type + "', 'cdr', '')");
  }
  template <class M>
  void message(int topic, double t, const M& m) {
    const auto bytes = r2::encode(m);
    sqlite3_stmt* s = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db_, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)", -1, &s, nullptr),
              SQLITE_OK);
    sqlite3_bind_int(s, 1, topic);
    sqlite3_bind_int64(s, 2, static_cast<sqlite3_int64>(t * 1e9));
    sqlite3_bind_blob(s, 3, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(s), SQLITE_DONE);
    sqlite3_finalize(s);
  }

 private:
  void exec(const std::string& sql) { ASSERT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql; }
  sqlite3* db_{nullptr};
};

r2::PoseStamped ee(double t, double x, double y, double z) {
  r2::PoseStamped p;
  p.header.stamp = r2::toTime(t);
  p.header.frame_id = "world";
  p.pose.position = {x, y, z};
  return p;
}

// Two clutch presses: the first toward object 2 with the goal topic saying 2, the second
// toward object 0 with no goal message after it (goal topic says 2 still: the label is the
// topic's latest value, as for ROS 1 bags).
fs::path writeRun(const std::string& name, bool goal_topic) {
  const fs::path file = fs::temp_directory_path() / name;
  BagWriter w(file);
  w.topic(1, "/intentguide/handle/clutch", "std_msgs/msg/Bool");
  w.topic(2, "/intentguide/sim/goal", "std_msgs/msg/Int32");
  w.topic(3, "/intentguide/objects", "geometry_msgs/msg/PoseArray");
  w.topic(4, "/intentguide/ee/pose", "geometry_msgs/msg/PoseStamped");
  w.topic(5, "/rosout", "rcl_interfaces/msg/Log");
  r2::PoseArray objects;
  for (double y : {-0.2, 0.0, 0.2}) {
    r2::Pose p;
    p.position = {0.6, y, 0.05};
    objects.poses.push_back(p);
  }
  double t = 100.0;
  for (int press = 0; press < 2; ++press) {
    w.message(3, t, objects);
    if (goal_topic && press == 0) w.message(2, t, r2::Int32{2});
    w.message(1, t, r2::Bool{true});
    const double target_y = press == 0 ? 0.2 : -0.2;
    for (int i = 0; i <= 100; ++i, t += 0.01) w.message(4, t, ee(t, 0.3 + 0.003 * i, 0.01 * i * target_y, 0.2 - 0.0015 * i));
    w.message(1, t, r2::Bool{false});
    t += 0.5;
  }
  return file;
}

}  // namespace

TEST(Ros2Bag2Trials, OneTrialPerClutchPressLabelledByTheGoalTopic) {
  const auto file = writeRun("intentguide_run_goal.db3", true);
  const auto trials = r2::bagToTrials(file.string());
  ASSERT_EQ(trials.size(), 2u);
  for (const auto& t : trials) {
    EXPECT_EQ(t.rows(), 101u);
    EXPECT_EQ(t.num_objects, 3);
    EXPECT_DOUBLE_EQ(t.t.front(), 0.0);
    EXPECT_NEAR(t.t.back(), 1.0, 1e-6);
    EXPECT_NEAR(t.object(0, 2).y(), 0.2, 1e-12);
    EXPECT_EQ(t.meta("goal_source").value(), "goal topic /intentguide/sim/goal");
    t.checkConsistent();
  }
  EXPECT_EQ(trials[0].goal.front(), 2);
  EXPECT_NEAR(trials[0].ee_position.back().x(), 0.6, 1e-9);
  EXPECT_EQ(trials[1].goal.back(), 2);  // the topic's latest value
  fs::remove(file);
}

TEST(Ros2Bag2Trials, WithoutAGoalTopicTheNearestObjectAtTheEnd) {
  const auto file = writeRun("intentguide_run_nogoal.db3", false);
  const auto trials = r2::bagToTrials(file.string());
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_EQ(trials[0].goal.front(), 2);
  EXPECT_EQ(trials[1].goal.front(), 0);
  EXPECT_EQ(trials[1].meta("goal_source").value(), "nearest object at the end");
  fs::remove(file);
}

TEST(Ros2Bag2Trials, AWrongTypeNamesFileMessageAndTopic) {
  const fs::path file = fs::temp_directory_path() / "intentguide_run_wrong.db3";
  {
    BagWriter w(file);
    w.topic(1, "/intentguide/ee/pose", "geometry_msgs/msg/PoseArray");
    w.message(1, 1.0, r2::PoseArray{});
  }
  try {
    (void)r2::bagToTrials(file.string());
    FAIL();
  } catch (const intentguide::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_EQ(e.line(), 1u);
    EXPECT_EQ(e.column(), "/intentguide/ee/pose");
    EXPECT_NE(what.find("expected geometry_msgs/msg/PoseStamped, found geometry_msgs/msg/PoseArray"), std::string::npos) << what;
  }
  fs::remove(file);
}

TEST(Ros2Bag2Trials, ATruncatedMessageIsAnInputError) {
  const fs::path file = fs::temp_directory_path() / "intentguide_run_trunc.db3";
  {
    BagWriter w(file);
    w.topic(1, "/intentguide/handle/clutch", "std_msgs/msg/Bool");
    w.message(1, 1.0, r2::String{"not a bool at all, far too long"});
  }
  EXPECT_THROW((void)r2::bagToTrials(file.string()), intentguide::InputError);
  fs::remove(file);
}

namespace {
r2::TransformStamped edge(double t, const std::string& parent, const std::string& child, double x, double y, double z,
                          double yaw) {
  r2::TransformStamped s;
  s.header.stamp = r2::toTime(t);
  s.header.frame_id = parent;
  s.child_frame_id = child;
  s.transform.translation = {x, y, z};
  s.transform.rotation = {0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
  return s;
}
}  // namespace

// A real arm's driver publishes the EE in /tf, not as a pose topic: with --ee-frame the EE is
// the frame's pose in the world frame, composed from /tf_static (world -> base, yawed 90° and
// offset) and /tf (base -> wrist -> tool0, both moving, one message per period). Without a
// clutch stream the whole bag is one trial.
TEST(Ros2Bag2Trials, TheEeFrameIsReadFromTfThroughTheStaticBase) {
  const fs::path file = fs::temp_directory_path() / "intentguide_run_tf.db3";
  {
    BagWriter w(file);
    w.topic(1, "/tf_static", "tf2_msgs/msg/TFMessage");
    w.topic(2, "/tf", "tf2_msgs/msg/TFMessage");
    w.topic(3, "/intentguide/objects", "geometry_msgs/msg/PoseArray");
    r2::PoseArray objects;
    objects.poses.resize(2);
    objects.poses[0].position = {0.6, -0.2, 0.05};
    objects.poses[1].position = {0.6, 0.2, 0.05};
    w.message(3, 10.0, objects);
    w.message(1, 10.0, r2::TFMessage{{edge(0.0, "world", "base", 0.3, 0.0, 0.0, M_PI / 2)}});
    for (int i = 0; i < 60; ++i) {
      const double t = 10.0 + 0.01 * i;
      w.message(
          2, t,
          r2::TFMessage{{edge(t, "base", "wrist", 0.002 * i, 0.0, 0.4, 0.0), edge(t, "wrist", "tool0", 0.0, 0.1, 0.0, 0.0)}});
    }
  }
  intentguide::RecordingOptions from_tf;
  from_tf.ee_frame = "tool0";
  const auto trials = r2::bagToTrials(file.string(), from_tf);
  ASSERT_EQ(trials.size(), 1u);
  const auto& t = trials[0];
  ASSERT_EQ(t.rows(), 60u);
  EXPECT_NEAR(t.t.back(), 0.59, 1e-6);
  // base is yawed 90°: its (x, 0.1) is the world's (-0.1, x), plus the base's 0.3 in x.
  for (std::size_t i : {std::size_t{0}, std::size_t{59}}) {
    const double x = 0.002 * static_cast<double>(i);
    EXPECT_NEAR((t.ee_position[i] - Eigen::Vector3d(0.3 - 0.1, x, 0.4)).norm(), 0.0, 1e-9) << i;
  }
  EXPECT_NEAR(t.ee_orientation.back().angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-9);
  // Without --ee-frame the same bag has no EE topic: no trial.
  EXPECT_TRUE(r2::bagToTrials(file.string()).empty());
  // The command line passes the frames on, and says what it looked for when it finds nothing.
  const fs::path out = fs::temp_directory_path() / "intentguide_run_tf_trials";
  fs::remove_all(out);
  auto cli = [](const std::string& args) {
    FILE* pipe = popen((std::string(INTENTGUIDE_CLI) + " bag2trials " + args + " 2>&1").c_str(), "r");
    std::string text;
    std::array<char, 4096> buf{};
    while (pipe && fgets(buf.data(), buf.size(), pipe)) text += buf.data();
    const int status = pipe ? pclose(pipe) : -1;
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, text);
  };
  const auto [ok, ok_text] = cli(file.string() + " --out " + out.string() + " --ee-frame tool0 --world-frame world");
  EXPECT_EQ(ok, 0) << ok_text;
  EXPECT_NE(ok_text.find("intentguide_run_tf_trial000.csv: 60 rows, 0.59 s, 2 objects"), std::string::npos) << ok_text;
  const auto [none, none_text] = cli(file.string() + " --out " + out.string() + " --ee-frame tool0 --world-frame base_link");
  EXPECT_NE(none, 0);
  EXPECT_NE(none_text.find("no trial found: no tool0 poses in base_link (from /tf and /tf_static)"), std::string::npos)
      << none_text;
  fs::remove_all(out);
  // A transform that closes a loop is refused, naming the file, the message and the topic.
  {
    BagWriter w(file);
    w.topic(2, "/tf", "tf2_msgs/msg/TFMessage");
    w.message(2, 1.0, r2::TFMessage{{edge(1.0, "base", "tool0", 0, 0, 0, 0), edge(1.0, "tool0", "base", 0, 0, 0, 0)}});
  }
  try {
    (void)r2::bagToTrials(file.string(), from_tf);
    FAIL() << "a loop was accepted";
  } catch (const intentguide::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.column(), "/tf");
    EXPECT_NE(what.find("the transform tool0 -> base is refused: the transform would close a loop"), std::string::npos) << what;
  }
  fs::remove(file);
}

// Objects that stand still for the whole recording (no perception recorded): given instead of
// the objects topic, which is then not read.
TEST(Ros2Bag2Trials, StaticObjectsReplaceTheObjectsTopic) {
  const auto file = writeRun("intentguide_run_static.db3", false);
  intentguide::RecordingOptions o;
  o.objects = {{0.6, -0.2, 0.05}, {0.6, 0.25, 0.05}};
  const auto trials = r2::bagToTrials(file.string(), o);
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_EQ(trials[0].num_objects, 2);
  EXPECT_NEAR(trials[0].object(0, 1).y(), 0.25, 1e-12);
  EXPECT_EQ(trials[0].goal.front(), 1);  // the nearest of the two at the end (the hand went to y 0.2)
  EXPECT_EQ(trials[1].goal.front(), 0);
  const fs::path out = fs::temp_directory_path() / "intentguide_run_static_trials";
  fs::remove_all(out);
  const std::string cmd = std::string(INTENTGUIDE_CLI) + " bag2trials " + file.string() + " --out " + out.string() +
                          " --object 0.6 -0.2 0.05 --object 0.6 0.25 0.05 > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_TRUE(fs::exists(out / "intentguide_run_static_trial001.csv"));
  const std::string odd = std::string(INTENTGUIDE_CLI) + " bag2trials " + file.string() + " --out " + out.string() +
                          " --force --object 0.6 -0.2 > /dev/null 2> " + (out / "stderr.txt").string();
  EXPECT_NE(std::system(odd.c_str()), 0) << "two numbers for an object were accepted";
  std::ifstream err(out / "stderr.txt");
  const std::string said((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(said.find("command line: option '--object': takes X Y Z (m) per object; found 2 numbers"), std::string::npos) << said;
  fs::remove_all(out);
  fs::remove(file);
}
