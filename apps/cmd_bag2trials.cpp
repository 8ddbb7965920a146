#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/core/trial.hpp"
#ifdef INTENTGUIDE_HAVE_ROS
#include "intentguide/ros/bag2trials.hpp"
#endif

namespace intentguide::apps {

void addBag2Trials(CLI::App& app, Registry& registry) {
  struct Options {
    std::string bag, out;
    bool force{false};
    std::string ee, objects, clutch, goal;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("bag2trials", "Turn a recorded ROS bag (rosbag record of a teleoperation run) into trial CSVs");
  cmd->add_option("bag", o->bag, "ROS 1 bag file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--force", o->force, "write into a folder that already holds trials");
  cmd->add_option("--ee-topic", o->ee, "geometry_msgs/PoseStamped EE pose (default /intentguide/ee/pose)");
  cmd->add_option("--objects-topic", o->objects, "geometry_msgs/PoseArray objects (default /intentguide/objects)");
  cmd->add_option("--clutch-topic", o->clutch, "std_msgs/Bool clutch: one trial per press (default /intentguide/handle/clutch)");
  cmd->add_option("--goal-topic", o->goal,
                  "std_msgs/Int32 intended object (default /intentguide/sim/goal; else nearest at the end)");
  registry["bag2trials"] = [o]() -> int {
#ifndef INTENTGUIDE_HAVE_ROS
    (void)o;
    throw std::runtime_error("this build has no ROS support (configure with -DINTENTGUIDE_WITH_ROS=ON)");
#else
    rosbridge::BagOptions opt;
    if (!o->ee.empty()) opt.topics.ee = o->ee;
    if (!o->objects.empty()) opt.topics.objects = o->objects;
    if (!o->clutch.empty()) opt.topics.clutch = o->clutch;
    if (!o->goal.empty()) opt.topics.goal = o->goal;
    const auto trials = rosbridge::bagToTrials(o->bag, opt);
    if (trials.empty())
      throw InputError(
          o->bag, 0, "",
          fmt::format("no trial found: no {} poses while the clutch was pressed and objects were known", opt.topics.ee));
    namespace fs = std::filesystem;
    fs::create_directories(o->out);
    const std::string stem = fs::path(o->bag).stem().string();
    for (std::size_t i = 0; i < trials.size(); ++i) {
      const fs::path file = fs::path(o->out) / fmt::format("{}_trial{:03d}.csv", stem, i);
      writeTrialCsv(file.string(), trials[i], o->force);
      fmt::print("{}: {} rows, {:.2f} s, {} objects, goal {} ({})\n", file.string(), trials[i].rows(), trials[i].t.back(),
                 trials[i].num_objects, trials[i].goal.front(), trials[i].meta("goal_source").value_or(""));
    }
    return 0;
#endif
  };
}

}  // namespace intentguide::apps
