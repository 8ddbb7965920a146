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
  registry["bag2trials"] = [o]() -> int {
    namespace fs = std::filesystem;
    const fs::path bag(o->bag);
    const bool ros2 = fs::is_directory(bag) || bag.extension() == ".db3" || bag.extension() == ".mcap";
    ros2::Bag2TrialsTopics topics;  // the same defaults as the ROS 1 reader's
    if (!o->ee.empty()) topics.ee = o->ee;
    if (!o->objects.empty()) topics.objects = o->objects;
    if (!o->clutch.empty()) topics.clutch = o->clutch;
    if (!o->goal.empty()) topics.goal = o->goal;
    std::vector<Trial> trials;
    if (ros2) {
      trials = ros2::bagToTrials(o->bag, topics, SegmenterOptions{}.min_duration, o->ee_frame, o->world_frame);
    } else {
#ifndef INTENTGUIDE_HAVE_ROS
      throw std::runtime_error("this build reads ROS 2 bags only (.db3); ROS 1 bags need -DINTENTGUIDE_WITH_ROS=ON");
#else
      rosbridge::BagOptions opt;
      opt.topics = {topics.ee, topics.objects, topics.clutch, topics.goal, topics.tf, topics.tf_static};
      opt.ee_frame = o->ee_frame;
      opt.world_frame = o->world_frame;
      trials = rosbridge::bagToTrials(o->bag, opt);
#endif
    }
    if (trials.empty()) {
      const std::string what = o->ee_frame.empty() ? topics.ee + " poses"
                                                   : fmt::format("{} poses in {} (from {} and {})", o->ee_frame, o->world_frame,
                                                                 topics.tf, topics.tf_static);
      throw InputError(o->bag, 0, "",
                       fmt::format("no trial found: no {} while the clutch was pressed and objects were known", what));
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
