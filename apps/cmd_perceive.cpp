#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "commands.hpp"
#include "intentguide/perception/config.hpp"
#ifdef INTENTGUIDE_HAVE_PCL
#include "intentguide/perception/tabletop.hpp"
#endif

namespace intentguide::apps {

void addPerceive(CLI::App& app, Registry& registry) {
  struct Options {
    std::string cloud, config;
    bool json{false}, times{false};
    std::vector<double> joints;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("perceive", "Find the table and the objects on it in a PCD point cloud");
  cmd->add_option("cloud", o->cloud, "PCD file (ascii, binary or binary_compressed)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--config", o->config, "perception YAML (default: config/perception.yaml values)");
  cmd->add_option("--joints", o->joints, "UR5 joint positions (6, rad): drop points on the arm")->expected(6);
  cmd->add_flag("--json", o->json, "print one JSON object (plane, plane_inliers, objects, warnings, times_ms)");
  cmd->add_flag("--times", o->times, "print the time of each stage");
  registry["perceive"] = [o]() -> int {
#ifndef INTENTGUIDE_HAVE_PCL
    (void)o;
    throw std::runtime_error("this build has no PCL perception (configure with -DINTENTGUIDE_WITH_PCL=ON)");
#else
    const perception::PerceptionConfig config =
        o->config.empty() ? perception::PerceptionConfig{} : perception::loadPerceptionConfig(o->config);
    std::optional<robot::Joints> joints;
    if (!o->joints.empty()) joints = Eigen::Map<const robot::Joints>(o->joints.data());
    const perception::PointCloud cloud = perception::loadPcd(o->cloud);
    perception::TabletopPipeline pipe(config.tabletop);
    const auto res = pipe.process(cloud, joints);
    const auto& t = res.times;
    if (o->json) {
      nlohmann::json j;
      j["plane"] = res.plane_found ? nlohmann::json{res.plane[0], res.plane[1], res.plane[2], res.plane[3]} : nlohmann::json();
      j["plane_inliers"] = res.plane_inliers;
      j["objects"] = nlohmann::json::array();
      int id = 0;
      for (const auto& ob : res.objects) {
        const Eigen::Quaterniond q(ob.rotation);
        j["objects"].push_back({{"id", id++},
                                {"center", {ob.center.x(), ob.center.y(), ob.center.z()}},
                                {"size", {ob.size.x(), ob.size.y(), ob.size.z()}},
                                {"orientation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
                                {"centroid", {ob.centroid.x(), ob.centroid.y(), ob.centroid.z()}},
                                {"points", ob.points}});
      }
      j["input_points"] = res.input_points;
      j["filtered_points"] = res.filtered_points;
      j["self_filtered"] = res.self_filtered;
      j["warnings"] = res.warnings;
      j["times_ms"] = {{"pass_through", t.pass_through}, {"voxel", t.voxel}, {"self_filter", t.self_filter},
                       {"normals", t.normals},           {"plane", t.plane}, {"prism", t.prism},
                       {"clusters", t.clusters},         {"boxes", t.boxes}, {"total", t.total}};
      fmt::print("{}\n", j.dump(2));
      return 0;
    }
    fmt::print("{}: {} points, {} after filtering{}\n", o->cloud, res.input_points, res.filtered_points,
               joints ? fmt::format(" ({} on the arm dropped)", res.self_filtered) : "");
    if (res.plane_found)
      fmt::print("table plane: {:.5f} x + {:.5f} y + {:.5f} z + {:.5f} = 0, {} inliers\n", res.plane[0], res.plane[1],
                 res.plane[2], res.plane[3], res.plane_inliers);
    for (const auto& w : res.warnings) fmt::print("warning: {}\n", w);
    if (!res.objects.empty()) fmt::print("{:>3}  {:>26}  {:>22}  {:>7}\n", "id", "centre (m)", "size (m)", "points");
    int id = 0;
    for (const auto& ob : res.objects)
      fmt::print("{:>3}  {:8.4f} {:8.4f} {:8.4f}  {:6.3f} {:6.3f} {:6.3f}  {:>7}\n", id++, ob.center.x(), ob.center.y(),
                 ob.center.z(), ob.size.x(), ob.size.y(), ob.size.z(), ob.points);
    if (o->times)
      fmt::print(
          "times (ms): pass-through {:.1f}, voxel {:.1f}, self-filter {:.1f}, normals {:.1f}, plane {:.1f}, prism {:.1f}, "
          "clusters {:.1f}, boxes {:.1f}, total {:.1f}\n",
          t.pass_through, t.voxel, t.self_filter, t.normals, t.plane, t.prism, t.clusters, t.boxes, t.total);
    return 0;
#endif
  };
}

}  // namespace intentguide::apps
