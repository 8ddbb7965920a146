#include "intentguide/perception/synthetic.hpp"

#include <cmath>
#include <numbers>

#include "intentguide/core/rng.hpp"

namespace intentguide::perception {
namespace {

struct Sampler {
  const SyntheticScene& scene;
  Eigen::Isometry3d world_to_sensor;
  Rng rng;
  std::vector<Eigen::Vector3f> out;

  void add(const Eigen::Vector3d& world) {
    Eigen::Vector3d p = world_to_sensor * world;
    for (int i = 0; i < 3; ++i) p[i] += rng.normal(0.0, scene.noise);
    out.push_back(p.cast<float>());
  }
  // Rectangle origin + s u + t v, s, t in [0, 1].
  void rectangle(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const int nu = std::max(1, static_cast<int>(std::ceil(u.norm() / scene.spacing)));
    const int nv = std::max(1, static_cast<int>(std::ceil(v.norm() / scene.spacing)));
    for (int i = 0; i <= nu; ++i)
      for (int j = 0; j <= nv; ++j) add(origin + (i / double(nu)) * u + (j / double(nv)) * v);
  }
  void box(const Object& o) {
    const Eigen::Vector3d h = 0.5 * o.size, c = o.center;
    const Eigen::Vector3d x(o.size.x(), 0, 0), y(0, o.size.y(), 0), z(0, 0, o.size.z());
    const Eigen::Vector3d lo = c - h;
    rectangle(lo + z, x, y);  // top
    rectangle(lo, x, z);      // -y face
    rectangle(lo + y, x, z);  // +y face
    rectangle(lo, y, z);      // -x face
    rectangle(lo + x, y, z);  // +x face
  }
  void cylinder(const Object& o) {
    const double r = 0.5 * o.size.x(), height = o.size.z();
    const Eigen::Vector3d base = o.center - Eigen::Vector3d(0, 0, 0.5 * height);
    const int na = std::max(8, static_cast<int>(std::ceil(2 * std::numbers::pi * r / scene.spacing)));
    const int nh = std::max(1, static_cast<int>(std::ceil(height / scene.spacing)));
    for (int a = 0; a < na; ++a) {
      const double t = 2 * std::numbers::pi * a / na;
      for (int k = 0; k <= nh; ++k) add(base + Eigen::Vector3d(r * std::cos(t), r * std::sin(t), height * k / nh));
    }
    const int nr = std::max(1, static_cast<int>(std::ceil(r / scene.spacing)));
    for (int i = 1; i <= nr; ++i) {  // top disc
      const double ri = r * i / nr;
      const int n = std::max(6, static_cast<int>(std::ceil(2 * std::numbers::pi * ri / scene.spacing)));
      for (int a = 0; a < n; ++a) {
        const double t = 2 * std::numbers::pi * a / n;
        add(base + Eigen::Vector3d(ri * std::cos(t), ri * std::sin(t), height));
      }
    }
    add(base + Eigen::Vector3d(0, 0, height));
  }
  void capsule(const robot::Capsule& c) {
    const Eigen::Vector3d axis = c.b - c.a;
    const double len = axis.norm();
    const Eigen::Vector3d w = len > 0 ? Eigen::Vector3d(axis / len) : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d u = w.unitOrthogonal(), v = w.cross(u);
    const int na = std::max(8, static_cast<int>(std::ceil(2 * std::numbers::pi * c.radius / scene.spacing)));
    const int nl = std::max(1, static_cast<int>(std::ceil(len / scene.spacing)));
    for (int a = 0; a < na; ++a) {
      const double t = 2 * std::numbers::pi * a / na;
      const Eigen::Vector3d radial = c.radius * (std::cos(t) * u + std::sin(t) * v);
      for (int k = 0; k <= nl; ++k) add(c.a + (len * k / nl) * w + radial);
      const int rings = na / 4;
      for (int k = 1; k <= rings; ++k) {  // hemispherical caps
        const double phi = 0.5 * std::numbers::pi * k / rings;
        add(c.a - c.radius * std::sin(phi) * w + std::cos(phi) * radial);
        add(c.b + c.radius * std::sin(phi) * w + std::cos(phi) * radial);
      }
    }
  }
};

}  // namespace

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image down
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << x, y, z;
  t.translation() = eye;
  return t;
}

PointCloud makeSyntheticCloud(const SyntheticScene& scene) {
  Sampler s{scene, scene.camera_to_world.inverse(), Rng(scene.seed), {}};
  const auto& t = scene.table;
  s.rectangle(Eigen::Vector3d(t.min.x(), t.min.y(), t.height), Eigen::Vector3d(t.max.x() - t.min.x(), 0, 0),
              Eigen::Vector3d(0, t.max.y() - t.min.y(), 0));
  for (const auto& o : scene.objects) {
    if (o.shape == Shape::Box)
      s.box(o);
    else
      s.cylinder(o);
  }
  if (scene.arm) {
    const robot::Ur5Kinematics kin;
    for (const auto& c : robot::ur5LinkCapsules(kin, *scene.arm, 0.0)) s.capsule(c);
  }
  for (int i = 0; i < scene.clutter_points; ++i)
    s.add(Eigen::Vector3d(s.rng.uniform(t.min.x(), t.max.x()), s.rng.uniform(t.min.y(), t.max.y()),
                          t.height + s.rng.uniform(0.0, 0.6)));
  PointCloud cloud;
  cloud.points = std::move(s.out);
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  return cloud;
}

}  // namespace intentguide::perception
