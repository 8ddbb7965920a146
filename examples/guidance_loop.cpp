// A guidance-only loop: no predictor, no robot model. Poses come from outside (here a hand
// that reaches in 2 s to 5 cm above an object and holds there, at 1 kHz); the goal and its
// probability come from whatever decides them (here fixed). Each period: the thesis's dual-phase potential toward the goal, then
// the force shaping a haptic handle needs (confidence scaling, frame change, 12 N saturation, slew-rate limit, a fault ramp when
// the input goes stale).
//
//   guidance_loop
#include <intentguide/guidance/force_shaper.hpp>
#include <intentguide/guidance/potentials.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

namespace ig = intentguide;

static const char* toString(ig::guidance::ShapeStatus s) {
  switch (s) {
    case ig::guidance::ShapeStatus::Ok: return "ok";
    case ig::guidance::ShapeStatus::Saturated: return "saturated";
    case ig::guidance::ShapeStatus::SlewLimited: return "slew-limited";
    case ig::guidance::ShapeStatus::Ramping: return "fault: ramping";
    case ig::guidance::ShapeStatus::Off: return "fault: off";
  }
  return "?";
}

int main() {
  const double rate = 1000.0;  // Hz, the device loop
  const double dt = 1.0 / rate;
  const Eigen::Vector3d goal{0.45, 0.10, 0.05};    // m, world: the object the operator reaches for
  const Eigen::Vector3d start{0.25, -0.15, 0.40};  // m, world: EE at the start
  const int num_objects = 4;
  const double p_goal = 0.8;  // the predictor's probability of that goal

  ig::guidance::PotentialConfig field;  // dual-phase law of the thesis (§4.3), defaults A = 2 J, σ = 0.15 m
  ig::guidance::ShapingConfig shaping;
  // The handle faces the robot: device x/y point the opposite way (the simulator's Rz(π)).
  shaping.device_to_robot = Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ig::guidance::ForceShaper shaper(shaping);

  std::printf("%6s %8s %10s %28s %s\n", "t [s]", "d [m]", "|F| [N]", "F device [N]", "status");
  for (int i = 0; i <= 2500; ++i) {
    const double t = i * dt;
    const double s = t < 2.0 ? 0.5 - 0.5 * std::cos(3.14159265358979323846 * t / 2.0) : 1.0;  // 2 s reach
    const Eigen::Vector3d ee = start + s * (goal + Eigen::Vector3d(0.0, 0.0, 0.05) - start);
    const bool healthy = t < 2.2;  // at 2.2 s the pose stream stops: the force ramps to zero
    const Eigen::Vector3d f_world = ig::guidance::attractiveForce(field, ee, goal);
    const auto status = shaper.step(f_world, Eigen::Quaterniond::Identity(), p_goal, num_objects, healthy, dt);
    if (i % 250 == 0 || i == 2100 || i == 2201 || i == 2205 || i == 2211) {
      const Eigen::Vector3d& f = shaper.command();
      std::printf("%6.3f %8.3f %10.3f   (%7.3f, %7.3f, %7.3f) %s\n", t, (goal - ee).norm(), f.norm(), f.x(), f.y(), f.z(),
                  toString(status));
    }
  }
  return 0;
}
