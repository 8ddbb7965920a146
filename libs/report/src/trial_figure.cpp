#include "intentguide/report/trial_figure.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "intentguide/core/geometry.hpp"

namespace intentguide::report {

Figure trialFigure(const Trial& tr) {
  Figure fig(2);
  const std::size_t n = tr.rows();
  const std::string title = fmt::format("{} {}", tr.meta("scene").value_or(tr.source), tr.meta("operator").value_or(""));
  Panel top("Top view: " + title, "x [m]", "y [m]");
  top.setEqualAspect(true);
  for (int k = 0; k < tr.num_objects; ++k) {
    Series path;
    path.color = paletteColor(k);
    path.width = 1.0;
    path.dashed = true;
    for (std::size_t r = 0; r < n; ++r) {
      path.x.push_back(tr.object(r, k).x());
      path.y.push_back(tr.object(r, k).y());
    }
    const Eigen::Vector3d& p = tr.object(n - 1, k);
    top.circle(p.x(), p.y(), 0.03, paletteColor(k), fmt::format("object {}", k));
    top.text(p.x() + 0.035, p.y(), fmt::format("{}", k));
    if ((tr.object(0, k) - p).norm() > 1e-6) top.add(std::move(path));
  }
  // EE path, one stretch per goal label, coloured by the intended object.
  for (std::size_t r = 0; r < n;) {
    Series s;
    const int g = tr.goal[r];
    s.color = g >= 0 ? paletteColor(g) : "#777777";
    s.width = 2.0;
    std::size_t e = r;
    while (e < n && tr.goal[e] == g) {
      s.x.push_back(tr.ee_position[e].x());
      s.y.push_back(tr.ee_position[e].y());
      ++e;
    }
    if (e < n) {
      s.x.push_back(tr.ee_position[e].x());
      s.y.push_back(tr.ee_position[e].y());
    }
    s.label = r == 0 ? "EE path (colour = goal)" : "";
    top.add(std::move(s));
    r = e;
  }
  fig.add(std::move(top));

  Panel speed("EE speed", "t [s]", "speed [m/s]");
  Series v;
  v.color = "#000000";
  for (std::size_t r = 1; r < n; ++r) {
    v.x.push_back(tr.t[r]);
    v.y.push_back((tr.ee_position[r] - tr.ee_position[r - 1]).norm() / (tr.t[r] - tr.t[r - 1]));
  }
  speed.add(std::move(v));
  fig.add(std::move(speed));

  Panel dist("Distance to each object", "t [s]", "distance [m]");
  Panel ang(tr.has_orientation ? "Angle between EE z axis and object" : "Angle between motion heading and object", "t [s]",
            "angle [deg]");
  for (int k = 0; k < tr.num_objects; ++k) {
    Series d, a;
    d.color = a.color = paletteColor(k);
    d.label = a.label = fmt::format("object {}", k);
    for (std::size_t r = 0; r < n; ++r) {
      const Eigen::Vector3d rel = tr.object(r, k) - tr.ee_position[r];
      d.x.push_back(tr.t[r]);
      d.y.push_back(rel.norm());
      Eigen::Vector3d axis;
      if (tr.has_orientation)
        axis = tr.ee_orientation[r] * Eigen::Vector3d::UnitZ();
      else
        axis = r > 0 ? Eigen::Vector3d(tr.ee_position[r] - tr.ee_position[r - 1]) : Eigen::Vector3d::Zero();
      a.x.push_back(tr.t[r]);
      a.y.push_back(angleBetween(axis, rel) * 180.0 / std::numbers::pi);
    }
    dist.add(std::move(d));
    ang.add(std::move(a));
  }
  fig.add(std::move(dist));
  fig.add(std::move(ang));
  return fig;
}

}  // namespace intentguide::report
