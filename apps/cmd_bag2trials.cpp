#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/core/trial.hpp"
#include "intentguide/core/trial_segmenter.hpp"
#include "intentguide/ros2/bag.hpp"
#ifdef INTENTGUIDE_HAVE_ROS
#include "intentguide/ros/bag2trials.hpp"
#endif

namespace intentguide::apps {

void addBag2Trials(CLI::App& app, Registry& registry) {
  struct Options {
    std::string bag, out;
    bool force{false};
    std::string ee, objects, clutch, goal, ee_frame, world_frame{"world"};
    std::vector<double> object_at;  ///< x y z per --object
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("bag2trials",
                                 "Turn a recorded ROS 1 bag (.bag) or ROS 2 bag (.db3, or the folder `ros2 bag record` writes) "
                                 "of a teleoperation run into trial CSVs");
  cmd->add_option("bag", o->bag, "ROS 1 .bag file, ROS 2 .db3 file or ROS 2 bag folder")->required()->check(CLI::ExistingPath);
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--force", o->force, "write into a folder that already holds trials");
  cmd->add_option("--ee-topic", o->ee, "geometry_msgs/PoseStamped EE pose (default /intentguide/ee/pose)");
  cmd->add_option("--objects-topic", o->objects, "geometry_msgs/PoseArray objects (default /intentguide/objects)");
  cmd->add_option("--clutch-topic", o->clutch, "std_msgs/Bool clutch: one trial per press (default /intentguide/handle/clutch)");
  cmd->add_option("--goal-topic", o->goal,
                  "std_msgs/Int32 intended object (default /intentguide/sim/goal; else nearest at the end)");
  cmd->add_option("--ee-frame", o->ee_frame,
                  "read the EE pose from /tf and /tf_static instead of --ee-topic: this frame's pose (e.g. tool0_controller, "
                  "as a real UR5's driver publishes it) in --world-frame");
  cmd->add_option("--world-frame", o->world_frame, "with --ee-frame: the frame of the EE poses and the objects (default world)");
  cmd->add_option("--object", o->object_at,
                  "X Y Z (m, world frame; repeat per object): objects that stand still for the whole recording, instead of "
                  "--objects-topic (a recording without perception)")
      ->expected(3)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  registry["bag2trials"] = [o]() -> int {
    namespace fs = std::filesystem;
    const fs::path bag(o->bag);
    const bool ros2 = fs::is_directory(bag) || bag.extension() == ".db3" || bag.extension() == ".mcap";
    RecordingOptions opt;  // ROS 1 and ROS 2 bags alike
    auto& topics = opt.topics;
    if (!o->ee.empty()) topics.ee = o->ee;
    if (!o->objects.empty()) topics.objects = o->objects;
    if (!o->clutch.empty()) topics.clutch = o->clutch;
    if (!o->goal.empty()) topics.goal = o->goal;
    opt.ee_frame = o->ee_frame;
    opt.world_frame = o->world_frame;
    if (o->object_at.size() % 3 != 0)
      throw InputError("", 0, "--object", fmt::format("takes X Y Z (m) per object; found {} numbers", o->object_at.size()),
                       "option");
    for (std::size_t i = 0; i + 2 < o->object_at.size(); i += 3) {
      const Eigen::Vector3d c(o->object_at[i], o->object_at[i + 1], o->object_at[i + 2]);
      if (!c.allFinite()) throw InputError("", 0, "--object", "must be three finite numbers (m)", "option");
      opt.objects.push_back(c);
    }
    std::vector<Trial> trials;
    if (ros2) {
      trials = ros2::bagToTrials(o->bag, opt);
    } else {
#ifndef INTENTGUIDE_HAVE_ROS
      throw std::runtime_error("this build reads ROS 2 bags only (.db3); ROS 1 bags need -DINTENTGUIDE_WITH_ROS=ON");
#else
      trials = rosbridge::bagToTrials(o->bag, opt);
#endif
    }
    if (trials.empty()) {
      const std::string what = o->ee_frame.empty() ? topics.ee + " poses"
                                                   : fmt::format("{} poses in {} (from {} and {})", o->ee_frame, o->world_frame,
                                                                 topics.tf, topics.tf_static);
      throw InputError(o->bag, 0, "",
                       fmt::format("no trial found: no {} while the clutch was pressed and objects were known{}", what,
                                   opt.objects.empty() ? fmt::format(" (from {}, or --object)", topics.objects) : ""));
    }
    fs::create_directories(o->out);
    const std::string stem = (fs::is_directory(bag) ? bag.filename() : bag.stem()).string();
    for (std::size_t i = 0; i < trials.size(); ++i) {
      const fs::path file = fs::path(o->out) / fmt::format("{}_trial{:03d}.csv", stem, i);
      writeTrialCsv(file.string(), trials[i], o->force);
      fmt::print("{}: {} rows, {:.2f} s, {} objects, goal {} ({})\n", file.string(), trials[i].rows(), trials[i].t.back(),
                 trials[i].num_objects, trials[i].goal.front(), trials[i].meta("goal_source").value_or(""));
    }
    return 0;
  };
}

}  // namespace intentguide::apps
