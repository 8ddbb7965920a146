#include "intentguide/sim/scenes.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace intentguide::sim {
namespace {

SceneObjectSpec makeObject(int id, const std::string& name, Shape shape, double x, double y, double w, double h) {
  SceneObjectSpec s;
  s.object.id = id;
  s.object.name = name;
  s.object.shape = shape;
  s.object.size = Eigen::Vector3d(w, w, h);
  s.object.center = Eigen::Vector3d(x, y, 0.5 * h);
  return s;
}

struct Slot {
  const char* name;
  Shape shape;
  double x, y, w, h;
};

SceneSpec fromSlots(const std::string& name, std::initializer_list<Slot> slots) {
  SceneSpec s;
  s.name = name;
  int id = 0;
  for (const Slot& sl : slots) {
    s.objects.push_back(makeObject(id, sl.name, sl.shape, sl.x, sl.y, sl.w, sl.h));
    ++id;
  }
  return s;
}

SceneSpec randomScene(Rng& rng, int n) {
  if (n < 1 || n > 12) throw std::invalid_argument(fmt::format("random scene: object count must be in [1, 12], got {}", n));
  SceneSpec s;
  s.name = "random";
  // Reachable annulus in front of the robot, away from the start pose.
  for (int id = 0; id < n; ++id) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 10000) throw std::runtime_error("random scene: cannot place objects without overlap");
      const double r = rng.uniform(0.45, 0.72);
      const double a = rng.uniform(-0.75, 0.95);
      const double x = r * std::cos(a);
      const double y = r * std::sin(a);
      const double w = rng.uniform(0.04, 0.09);
      const double h = rng.uniform(0.05, 0.16);
      const Shape shape = rng.bernoulli(0.5) ? Shape::Box : Shape::Cylinder;
      bool ok = true;
      for (const auto& o : s.objects) {
        const double sep = std::hypot(o.object.center.x() - x, o.object.center.y() - y);
        if (sep < 0.5 * (o.object.size.x() + w) * std::numbers::sqrt2 + 0.06) ok = false;
      }
      if (!ok) continue;
      s.objects.push_back(makeObject(id, fmt::format("{}{}", toString(shape), id), shape, x, y, w, h));
      break;
    }
  }
  return s;
}

}  // namespace

void SceneSpec::objectsAt(double t, std::vector<Object>& out) const {
  out.resize(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SceneObjectSpec& s = objects[i];
    out[i] = s.object;
    const double w = 2.0 * std::numbers::pi * t / s.motion.period + s.motion.phase;
    switch (s.motion.kind) {
      case ObjectMotion::Kind::Static: break;
      case ObjectMotion::Kind::Oscillate: out[i].center += s.motion.amplitude * std::sin(w); break;
      case ObjectMotion::Kind::Circle:
        out[i].center += s.motion.amplitude.x() *
                         Eigen::Vector3d(std::cos(w) - std::cos(s.motion.phase), std::sin(w) - std::sin(s.motion.phase), 0.0);
        break;
    }
  }
}

std::vector<Object> SceneSpec::objectsAt(double t) const {
  std::vector<Object> out;
  objectsAt(t, out);
  return out;
}

bool SceneSpec::isDynamic() const {
  for (const auto& o : objects)
    if (o.motion.kind != ObjectMotion::Kind::Static) return true;
  return false;
}

const std::vector<std::string>& sceneNames() {
  static const std::vector<std::string> names{"training", "random", "objects3", "objects7", "dynamic"};
  return names;
}

SceneSpec makeScene(const std::string& name, Rng& rng, int random_objects) {
  constexpr Shape B = Shape::Box;
  constexpr Shape C = Shape::Cylinder;
  if (name == "training")
    return fromSlots(name, {{"red_box", B, 0.55, -0.30, 0.06, 0.10},
                            {"blue_cylinder", C, 0.68, -0.05, 0.07, 0.12},
                            {"green_box", B, 0.62, 0.25, 0.05, 0.08},
                            {"yellow_cylinder", C, 0.42, 0.45, 0.06, 0.14}});
  if (name == "objects3")
    return fromSlots(name, {{"left_box", B, 0.58, -0.28, 0.06, 0.10},
                            {"centre_cylinder", C, 0.66, 0.08, 0.07, 0.12},
                            {"right_box", B, 0.50, 0.42, 0.06, 0.09}});
  if (name == "objects7")
    return fromSlots(name, {{"box0", B, 0.48, -0.38, 0.05, 0.09},
                            {"cyl1", C, 0.64, -0.26, 0.06, 0.12},
                            {"box2", B, 0.70, -0.04, 0.05, 0.08},
                            {"cyl3", C, 0.52, 0.02, 0.05, 0.14},
                            {"box4", B, 0.68, 0.20, 0.06, 0.10},
                            {"cyl5", C, 0.55, 0.36, 0.06, 0.11},
                            {"box6", B, 0.40, 0.52, 0.05, 0.09}});
  if (name == "dynamic") {
    SceneSpec s = fromSlots(name, {{"static_box", B, 0.55, -0.30, 0.06, 0.10},
                                   {"sliding_box", B, 0.66, -0.02, 0.06, 0.08},
                                   {"circling_cylinder", C, 0.60, 0.28, 0.06, 0.12},
                                   {"static_cylinder", C, 0.42, 0.45, 0.06, 0.14}});
    s.objects[1].motion = {ObjectMotion::Kind::Oscillate, Eigen::Vector3d(0.0, 0.12, 0.0), 9.0, 0.0};
    s.objects[2].motion = {ObjectMotion::Kind::Circle, Eigen::Vector3d(0.08, 0.0, 0.0), 12.0, 0.0};
    return s;
  }
  if (name == "random") return randomScene(rng, random_objects);
  std::string valid;
  for (const auto& n : sceneNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument(fmt::format("unknown scene '{}' (valid: {})", name, valid));
}

}  // namespace intentguide::sim
