#include "intentguide/sim/families.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace intentguide::sim {
namespace {

using Eigen::Vector3d;
constexpr double kDt = 0.002;  // s, dense truth grid
constexpr double kPi = 3.14159265358979323846;

double minJerk(double tau) noexcept {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

// Fitts' law: T = a + b log2(2D/W + 1), W = 2 cm.
double fittsDuration(double distance, double b, double speed) noexcept {
  return (0.25 + b * std::log2(2.0 * distance / 0.02 + 1.0)) * speed;
}

Vector3d unitPerpendicular(const Vector3d& d, Rng& rng) {
  Vector3d r(rng.normal(), rng.normal(), rng.normal());
  Vector3d p = r - r.dot(d.normalized()) * d.normalized();
  if (p.norm() < 1e-9) p = d.unitOrthogonal();
  return p.normalized();
}

struct SceneLayout {
  std::vector<Vector3d> objects0;  // positions at t = 0
  std::vector<Vector3d> velocity;  // m/s each
  Vector3d start;
  std::vector<double> approach_height;  // m above the object centre the hand ends
  // Moving objects travel straight and bounce off the edges of the table area
  // (x 0.25–0.85 m, y ±0.45 m), so a long trial never chases an object off the table.
  [[nodiscard]] Vector3d object(int k, double t) const {
    Vector3d p = objects0[static_cast<std::size_t>(k)] + velocity[static_cast<std::size_t>(k)] * t;
    p.x() = bounce(p.x(), 0.25, 0.85);
    p.y() = bounce(p.y(), -0.45, 0.45);
    return p;
  }
  static double bounce(double x, double lo, double hi) {
    const double span = hi - lo;
    const double u = std::fmod(std::fmod(x - lo, 2.0 * span) + 2.0 * span, 2.0 * span);
    return lo + (u <= span ? u : 2.0 * span - u);
  }
  [[nodiscard]] Vector3d approach(int k, double t) const {
    return object(k, t) + Vector3d(0, 0, approach_height[static_cast<std::size_t>(k)]);
  }
  [[nodiscard]] int count() const { return static_cast<int>(objects0.size()); }
};

SceneLayout makeLayout(Rng& rng, int n, bool moving) {
  SceneLayout s;
  double spacing = rng.uniform(0.08, 0.40);
  const bool clusters = rng.bernoulli(0.3);
  const bool heights = rng.bernoulli(0.35);
  Vector3d centres[2] = {{rng.uniform(0.4, 0.7), rng.uniform(-0.3, 0.0), 0.0},
                         {rng.uniform(0.4, 0.7), rng.uniform(0.0, 0.3), 0.0}};
  for (int attempt = 0; static_cast<int>(s.objects0.size()) < n; ++attempt) {
    if (attempt > 300) {  // does not fit: tighten the spacing and start over
      spacing = std::max(0.08, spacing * 0.85);
      s.objects0.clear();
      attempt = 0;
    }
    Vector3d p;
    if (clusters) {
      const Vector3d& c = centres[rng.index(2)];
      p = c + Vector3d(rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15), 0.0);
    } else {
      p = Vector3d(rng.uniform(0.35, 0.8), rng.uniform(-0.4, 0.4), 0.0);
    }
    p.z() = heights ? rng.uniform(0.02, 0.28) : rng.uniform(0.02, 0.06);
    bool ok = true;
    for (const auto& q : s.objects0) ok = ok && (q - p).norm() >= spacing;
    if (ok) s.objects0.push_back(p);
  }
  s.velocity.assign(static_cast<std::size_t>(n), Vector3d::Zero());
  if (moving) {
    const bool conveyor = rng.bernoulli(0.5);
    const double a = rng.uniform(0, 2 * kPi);
    for (auto& v : s.velocity) {
      const double b = conveyor ? a : rng.uniform(0, 2 * kPi);
      v = rng.uniform(0.01, 0.04) * Vector3d(std::cos(b), std::sin(b), 0.0);
    }
  }
  for (int attempt = 0;; ++attempt) {
    s.start = Vector3d(rng.uniform(0.12, 0.35), rng.uniform(-0.3, 0.3), rng.uniform(0.25, 0.45));
    double dmin = 1e9;
    for (const auto& q : s.objects0) dmin = std::min(dmin, (q - s.start).norm());
    if (dmin > 0.15 || attempt > 100) break;
  }
  for (int k = 0; k < n; ++k) s.approach_height.push_back(rng.uniform(0.0, 0.06));
  return s;
}

// Positions (relative to `from`) of one stroke of a planned family, every kDt from 0.
std::vector<Vector3d> minJerkStroke(const Vector3d& delta, double duration, const Vector3d& bow) {
  const int n = std::max(2, static_cast<int>(std::ceil(duration / kDt)) + 1);
  std::vector<Vector3d> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double s = minJerk(i * kDt / duration);
    out[static_cast<std::size_t>(i)] = delta * s + bow * std::sin(kPi * s);
  }
  return out;
}

struct Operator {
  double fitts_b{0.25};  // s/bit
  double speed{1.0};     // duration factor
};

std::vector<Vector3d> planStroke(Family f, const Vector3d& from, const Vector3d& to, const SceneLayout& scene, int goal,
                                 double t0, Rng& rng, const Operator& op) {
  const Vector3d delta = to - from;
  const double d = std::max(delta.norm(), 1e-3);
  const double duration = fittsDuration(d, op.fitts_b, op.speed);
  if (f == Family::ViaPoint) {
    // Detour over or around the distractor closest to the straight line, else sideways.
    int obstacle = -1;
    double best = 0.10;
    for (int k = 0; k < scene.count(); ++k) {
      if (k == goal) continue;
      const Vector3d q = scene.object(k, t0) - from;
      const double s = std::clamp(q.dot(delta) / (d * d), 0.0, 1.0);
      const double off = (q - s * delta).norm();
      if (s > 0.1 && s < 0.9 && off < best) best = off, obstacle = k;
    }
    Vector3d bow;
    if (obstacle >= 0 && rng.bernoulli(0.5)) {
      bow = Vector3d(0, 0, rng.uniform(0.08, 0.18));  // lift over it
    } else if (obstacle >= 0) {
      const Vector3d q = scene.object(obstacle, t0) - from;
      Vector3d side = delta.cross(Vector3d::UnitZ()).normalized();
      if (side.dot(q) > 0) side = -side;
      bow = side * rng.uniform(0.08, 0.16);
    } else {
      bow = unitPerpendicular(delta, rng) * rng.uniform(0.15, 0.45) * d;
    }
    return minJerkStroke(delta, duration * rng.uniform(1.1, 1.4), bow);
  }
  if (f == Family::Hesitant && scene.count() > 1) {
    int other = rng.index(scene.count() - 1);
    if (other >= goal) ++other;
    const Vector3d mid = 0.5 * (to + scene.approach(other, t0));
    const Vector3d hover = from + rng.uniform(0.35, 0.7) * (mid - from);
    auto first = minJerkStroke(hover - from, fittsDuration((hover - from).norm(), op.fitts_b, op.speed), Vector3d::Zero());
    const double hover_s = rng.uniform(0.5, 2.5);
    const Vector3d drift = unitPerpendicular(mid - from, rng) * rng.uniform(0.003, 0.012);
    const double hz = rng.uniform(0.4, 1.2);
    const int nh = static_cast<int>(hover_s / kDt);
    for (int i = 1; i <= nh; ++i) first.push_back(hover - from + drift * std::sin(2 * kPi * hz * i * kDt));
    const Vector3d here = from + first.back();
    const auto second = minJerkStroke(to - here, fittsDuration((to - here).norm(), op.fitts_b, op.speed), Vector3d::Zero());
    for (std::size_t i = 1; i < second.size(); ++i) first.push_back(here - from + second[i]);
    return first;
  }
  // MinJerk: a slight bow, then a corrective sub-movement superposed near the end.
  const Vector3d bow = unitPerpendicular(delta, rng) * rng.uniform(0.0, 0.12) * d;
  const Vector3d miss = Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.04 * d;
  auto main = minJerkStroke(delta + miss, duration, bow);
  const double corr_t = rng.uniform(0.25, 0.45);
  const auto corr = minJerkStroke(-miss, corr_t, Vector3d::Zero());
  const std::size_t onset = main.size() * 7 / 10;
  for (std::size_t i = 0; i < corr.size(); ++i) {
    const std::size_t j = onset + i;
    if (j < main.size())
      main[j] += corr[i];
    else
      main.push_back(main.back() - (j > onset ? corr[i - 1] : Vector3d::Zero()) + corr[i]);
  }
  return main;
}

struct Truth {
  std::vector<Vector3d> p;
  std::vector<int> goal;
  void push(const Vector3d& x, int g) {
    p.push_back(x);
    goal.push_back(g);
  }
  [[nodiscard]] double time() const { return static_cast<double>(p.size() - 1) * kDt; }
};

int otherGoal(Rng& rng, int n, int current) {
  int g = rng.index(n - 1);
  return g >= current ? g + 1 : g;
}

// MinJerk, ViaPoint, Hesitant: planned strokes; a change of mind superposes the new stroke on
// the aborted one (velocity blend over 0.2-0.35 s), then a correction closes what is left.
void planned(Family f, const SceneLayout& scene, int goal, double change_frac, Rng& rng, const Operator& op, Truth& out) {
  const double reach_t = fittsDuration((scene.approach(goal, 0) - scene.start).norm(), op.fitts_b, op.speed);
  auto a = planStroke(f, scene.start, scene.approach(goal, reach_t), scene, goal, 0.0, rng, op);
  int g = goal;
  std::size_t switch_at = a.size() + 1;
  int goal_b = goal;
  if (change_frac > 0) {
    switch_at = static_cast<std::size_t>(change_frac * static_cast<double>(a.size()));
    goal_b = otherGoal(rng, scene.count(), goal);
  }
  out.push(scene.start, g);
  for (std::size_t i = 1; i < a.size() && i <= switch_at; ++i) out.push(scene.start + a[i], g);
  if (switch_at < a.size()) {
    g = goal_b;
    const Vector3d here = out.p.back();
    const double t0 = out.time();
    const double tb = fittsDuration((scene.approach(g, t0) - here).norm(), op.fitts_b, op.speed);
    const auto b =
        planStroke(f == Family::Hesitant ? Family::MinJerk : f, here, scene.approach(g, t0 + tb), scene, g, t0, rng, op);
    const double blend = rng.uniform(0.2, 0.35);
    Vector3d x = here;
    for (std::size_t i = 1; i < b.size(); ++i) {
      const double w = minJerk(static_cast<double>(i) * kDt / blend);
      const std::size_t ia = switch_at + i;
      const Vector3d va = ia < a.size() ? Vector3d(a[ia] - a[ia - 1]) : Vector3d::Zero();
      x += va * (1.0 - w) + (b[i] - b[i - 1]);
      out.push(x, g);
    }
  }
  // Close what is left (moving objects, blends) with short corrective strokes.
  for (int c = 0; c < 3; ++c) {
    const Vector3d err = scene.approach(g, out.time() + 0.3) - out.p.back();
    if (err.norm() < 0.01) break;
    const auto corr = minJerkStroke(err, std::max(0.25, fittsDuration(err.norm(), op.fitts_b, op.speed) * 0.6), Vector3d::Zero());
    const Vector3d base = out.p.back();
    for (std::size_t i = 1; i < corr.size(); ++i) out.push(base + corr[i], g);
  }
}

// Todorov & Jordan (2002): per axis e = [p − r, v, f], p'' = f/m, f' = (u − f)/τ; finite-
// horizon LQR (effort cost, terminal position/velocity/force cost); u·(1 + c ε) motor noise.
void ofc(const SceneLayout& scene, int goal, double change_frac, Rng& rng, const Operator& op, Truth& out) {
  const double tau = 0.04, m = 1.0, c_noise = rng.uniform(0.3, 0.8), r_u = 1e-7 * rng.uniform(0.5, 2.0);
  Eigen::Matrix3d A;
  A << 1, kDt, 0, 0, 1, kDt / m, 0, 0, 1 - kDt / tau;
  const Eigen::Vector3d B(0, 0, kDt / tau);
  auto gains = [&](int steps) {
    std::vector<Eigen::RowVector3d> L(static_cast<std::size_t>(steps));
    Eigen::Matrix3d S = Eigen::Vector3d(1.0, 0.02, 1e-4).asDiagonal();
    for (int i = steps - 1; i >= 0; --i) {
      const double denom = r_u + B.dot(S * B);
      const Eigen::RowVector3d Li = (B.transpose() * S * A) / denom;
      S = A.transpose() * S * (A - B * Li);
      S = 0.5 * (S + S.transpose()).eval();
      L[static_cast<std::size_t>(i)] = Li;
    }
    return L;
  };
  Eigen::Matrix<double, 3, 3> state;  // columns: x, y, z axes; rows: p, v, f
  state.setZero();
  state.row(0) = scene.start.transpose();
  int g = goal;
  double horizon = fittsDuration((scene.approach(g, 0) - scene.start).norm(), op.fitts_b, op.speed);
  auto L = gains(static_cast<int>(horizon / kDt));
  const double switch_t = change_frac > 0 ? change_frac * horizon : 1e9;
  std::size_t k = 0;
  const double dwell = rng.uniform(0.2, 0.6);
  out.push(scene.start, g);
  for (double t = kDt;; t += kDt) {
    if (t >= switch_t && g == goal) {
      g = otherGoal(rng, scene.count(), goal);
      const Vector3d here = state.row(0).transpose();
      horizon = fittsDuration((scene.approach(g, t) - here).norm(), op.fitts_b, op.speed);
      L = gains(static_cast<int>(horizon / kDt));
      k = 0;
    }
    const Vector3d r = scene.approach(g, t);
    const auto& Lk = L[std::min(k, L.size() - 1)];
    for (int ax = 0; ax < 3; ++ax) {
      Eigen::Vector3d e = state.col(ax);
      e(0) -= r(ax);
      double u = -Lk.dot(e);
      u *= 1.0 + c_noise * rng.normal();  // signal-dependent noise
      e = A * e + B * u;
      e(0) += r(ax);
      state.col(ax) = e;
    }
    ++k;
    out.push(state.row(0).transpose(), g);
    if (k >= L.size() && (static_cast<double>(k - L.size()) * kDt) > dwell) break;
    if (t > 20.0) break;
  }
}

// Slow clutch teleoperation: a long pause, then strokes and clutch pauses.
void teleop(const SceneLayout& scene, int goal, double change_frac, Rng& rng, Truth& out) {
  const double v = rng.uniform(0.02, 0.07);          // m/s stroke speed
  const double heading_sd = rng.uniform(0.25, 0.5);  // rad
  const double pause_max = rng.uniform(1.0, 4.0);    // s
  int g = goal;
  out.push(scene.start, g);
  auto hold = [&](double seconds) {
    const int n = static_cast<int>(seconds / kDt);
    for (int i = 0; i < n; ++i) out.push(out.p.back(), g);
  };
  hold(rng.uniform(1.0, 8.0));
  const double total_guess = (scene.approach(g, 0) - scene.start).norm() / v * 2.0 + 5.0;
  const double switch_t = change_frac > 0 ? out.time() + change_frac * total_guess : 1e9;
  for (int stroke = 0; stroke < 40 && out.time() < 60.0; ++stroke) {
    if (out.time() >= switch_t && g == goal) g = otherGoal(rng, scene.count(), goal);
    const Vector3d here = out.p.back();
    const Vector3d rem = scene.approach(g, out.time() + 1.0) - here;
    const double d = rem.norm();
    if (d < 0.015) break;
    const bool last = d < 0.06;
    const double len = last ? d : std::max(std::min(d, 0.03), d * rng.uniform(0.2, 0.55));
    const Vector3d axis = unitPerpendicular(rem, rng);
    const Vector3d dir = Eigen::AngleAxisd(rng.normal(0.0, heading_sd * (last ? 0.3 : 1.0)), axis) * rem.normalized();
    const auto s = minJerkStroke(dir * len, std::max(0.4, 1.875 * len / v), Vector3d::Zero());
    for (std::size_t i = 1; i < s.size(); ++i) out.push(here + s[i], g);
    hold(rng.uniform(0.3, pause_max));
  }
  // Out of patience (60 s): one last stroke onto the goal, of at most 4 s.
  const Vector3d rem = scene.approach(g, out.time() + 1.0) - out.p.back();
  if (rem.norm() >= 0.015) {
    const Vector3d here = out.p.back();
    const auto s = minJerkStroke(rem, std::clamp(1.875 * rem.norm() / v, 0.4, 4.0), Vector3d::Zero());
    for (std::size_t i = 1; i < s.size(); ++i) out.push(here + s[i], g);
  }
}

// Joystick teleoperation with mode switching (Herlant, Holladay & Srinivasa 2016; Newman et al.
// 2018, HARMONIC): a 2-axis stick commands the EE velocity in one mode at a time, x-y or z
// (the wrist's modes are left out: the tool never turns); the arm follows the command through a
// first-order lag. A long pause, then per mode: deflections toward the goal's coordinates in
// that mode (both axes with a direction error, or one axis at a time), each released when the
// remaining distance looks covered (the arm coasts on: over- and undershoot), corrected until
// within 1-2 cm; a pause for each mode switch. x-y first in most trials, z first in the rest,
// then often one more x-y pass. Constant-speed segments along axes, not strokes at the goal.
void joystick(const SceneLayout& scene, int goal, double change_frac, Rng& rng, Truth& out) {
  const double v_max = rng.uniform(0.03, 0.09);      // m/s per deflection
  const double lag = rng.uniform(0.08, 0.3);         // s, the arm's velocity response
  const double heading_sd = rng.uniform(0.1, 0.35);  // rad, direction error of a two-axis deflection
  const bool one_axis = rng.bernoulli(0.4);          // x, then y, instead of both at once
  const double tol = rng.uniform(0.01, 0.02);        // m, what the operator accepts per mode
  int g = goal;
  Vector3d x = scene.start, v = Vector3d::Zero(), cmd = Vector3d::Zero();
  out.push(x, g);
  const auto tick = [&] {
    v += kDt / (lag + kDt) * (cmd - v);
    x += v * kDt;
    out.push(x, g);
  };
  const auto hold = [&](double seconds) {
    cmd.setZero();
    for (int i = static_cast<int>(seconds / kDt); i > 0; --i) tick();
  };
  hold(rng.uniform(1.0, 6.0));
  const double total_guess = (scene.approach(g, 0) - scene.start).norm() / v_max * 1.5 + 4.0;
  const double switch_t = change_frac > 0 ? out.time() + change_frac * total_guess : 1e9;
  const auto changing = [&] { return out.time() >= switch_t && g == goal; };  // the change of mind is due
  const auto drive = [&](bool z_mode) {
    for (int tries = 0; tries < 8 && out.time() < 60.0; ++tries) {
      if (changing()) g = otherGoal(rng, scene.count(), goal);
      Vector3d err = scene.approach(g, out.time() + 1.0) - x;
      if (z_mode)
        err.head<2>().setZero();
      else
        err.z() = 0;
      if (err.norm() < tol) return;
      Vector3d dir;
      if (z_mode) {
        dir = Vector3d(0, 0, err.z() > 0 ? 1.0 : -1.0);
      } else if (one_axis) {
        dir = std::abs(err.x()) > std::abs(err.y()) ? Vector3d(err.x() > 0 ? 1.0 : -1.0, 0, 0)
                                                    : Vector3d(0, err.y() > 0 ? 1.0 : -1.0, 0);
      } else {
        dir = Eigen::AngleAxisd(rng.normal(0.0, heading_sd), Vector3d::UnitZ()) * err.normalized();
      }
      const double speed = v_max * rng.uniform(0.6, 1.0);
      const double lead = rng.uniform(-0.1, 0.3);  // s: released this long before the target looks reached
      cmd = speed * dir;
      for (int i = 0; i < static_cast<int>(30.0 / kDt) && out.time() < 60.0; ++i) {
        tick();
        if (changing()) break;  // a change of mind: release, re-aim
        if ((scene.approach(g, out.time()) - x).dot(dir) <= speed * lead) break;
      }
      hold(rng.uniform(0.2, 0.8));  // release, look, deflect again
    }
  };
  const bool z_first = rng.bernoulli(0.25);
  drive(z_first);
  hold(rng.uniform(0.5, 2.0));  // mode switch
  drive(!z_first);
  if (rng.bernoulli(0.6)) {  // one more x-y pass (z moved the arm, or x-y was left rough)
    hold(rng.uniform(0.5, 2.0));
    drive(false);
  }
  hold(rng.uniform(0.3, 1.0));
}

Eigen::Quaterniond axisToQuaternion(const Vector3d& axis, double roll) {
  return Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis) *
         Eigen::Quaterniond(Eigen::AngleAxisd(roll, Vector3d::UnitZ()));
}

}  // namespace

const char* toString(Family f) noexcept {
  switch (f) {
    case Family::MinJerk: return "minjerk";
    case Family::Ofc: return "ofc";
    case Family::ViaPoint: return "viapoint";
    case Family::Hesitant: return "hesitant";
    case Family::Teleop: return "teleop";
    case Family::Joystick: return "joystick";
  }
  return "?";
}
const char* toString(Wrist w) noexcept {
  switch (w) {
    case Wrist::Lead: return "lead";
    case Wrist::Lag: return "lag";
    case Wrist::Fixed: return "fixed";
  }
  return "?";
}
Family familyFromString(const std::string& name) {
  for (Family f : allFamilies())
    if (name == toString(f)) return f;
  throw std::invalid_argument("unknown operator family '" + name + "' (minjerk, ofc, viapoint, hesitant, teleop, joystick)");
}
std::vector<Family> allFamilies() {
  return {Family::MinJerk, Family::Ofc, Family::ViaPoint, Family::Hesitant, Family::Teleop, Family::Joystick};
}

SensorConditions randomSensorConditions(Rng& rng) {
  SensorConditions s;
  s.rate_hz = std::exp(rng.uniform(std::log(20.0), std::log(200.0)));
  s.jitter = rng.bernoulli(0.5) ? rng.uniform(0.0, 0.2) : 0.0;
  s.drop_probability = rng.bernoulli(0.4) ? rng.uniform(0.0, 0.05) : 0.0;
  s.position_noise_m = rng.uniform(0.0005, 0.003);
  s.drift_m_per_sqrt_s = rng.bernoulli(0.5) ? rng.uniform(0.0, 0.002) : 0.0;
  s.orientation_noise_rad = rng.uniform(1.0, 5.0) * kPi / 180.0;
  s.object_noise_m = rng.uniform(0.001, 0.004);
  s.flicker_probability = rng.bernoulli(0.3) ? rng.uniform(0.0, 0.02) : 0.0;
  s.position_only = rng.bernoulli(0.3);
  return s;
}

Trial generateFamilyTrial(const FamilyTrialOptions& o, std::uint64_t seed) {
  if (o.min_objects < 2 || o.max_objects < o.min_objects)
    throw std::invalid_argument("generateFamilyTrial: need 2 <= min_objects <= max_objects");
  Rng rng(seed);
  const int n = o.min_objects + rng.index(o.max_objects - o.min_objects + 1);
  const bool moving = rng.bernoulli(o.moving_probability);
  const SceneLayout scene = makeLayout(rng, n, moving);
  const int goal = rng.index(n);
  const double change_frac = rng.bernoulli(o.change_of_mind_probability) ? rng.uniform(0.25, 0.6) : 0.0;
  Operator op{rng.uniform(0.18, 0.35), rng.uniform(0.8, 1.8)};
  Truth truth;
  switch (o.family) {
    case Family::Ofc: ofc(scene, goal, change_frac, rng, op, truth); break;
    case Family::Teleop: teleop(scene, goal, change_frac, rng, truth); break;
    case Family::Joystick: joystick(scene, goal, change_frac, rng, truth); break;
    default: planned(o.family, scene, goal, change_frac, rng, op, truth); break;
  }
  if (o.family != Family::Teleop && o.family != Family::Joystick) {  // hold still a moment at the goal
    const int dwell = static_cast<int>(rng.uniform(0.1, 0.5) / kDt);
    for (int i = 0; i < dwell; ++i) truth.push(truth.p.back(), truth.goal.back());
  }
  // Wrist.
  // Half the operators aim the tool at the goal (people orient a grasp toward the object while
  // reaching); a quarter lag behind the motion, a quarter never turn the wrist.
  const double wrist_draw = rng.uniform();
  const Wrist wrist = o.family == Family::Joystick ? Wrist::Fixed  // its wrist modes are left out
                      : wrist_draw < 0.5           ? Wrist::Lead
                      : wrist_draw < 0.75          ? Wrist::Lag
                                                   : Wrist::Fixed;
  const double el = rng.uniform(0.5, 1.5), az = rng.uniform(-0.7, 0.7);
  const Vector3d a0 = Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el)).normalized();
  const double roll = rng.uniform(-kPi, kPi);
  const double wrist_tau = wrist == Wrist::Lead ? rng.uniform(0.2, 0.5) : rng.uniform(1.0, 3.0);
  const double lag_part = rng.uniform(0.3, 0.7);
  std::vector<Vector3d> axis(truth.p.size(), a0);
  bool onset = false;
  for (std::size_t i = 1; i < truth.p.size(); ++i) {
    const Vector3d vel = (truth.p[i] - truth.p[i - 1]) / kDt;
    onset = onset || vel.norm() > 0.02;
    Vector3d target = axis[i - 1];
    if (onset && wrist == Wrist::Lead) {
      const Vector3d rel = scene.object(truth.goal[i], static_cast<double>(i) * kDt) - truth.p[i];
      if (rel.norm() > 0.03) target = rel.normalized();
    } else if (onset && wrist == Wrist::Lag && vel.norm() > 0.02) {
      target = (a0 + lag_part * (vel.normalized() - a0)).normalized();
    }
    axis[i] = (axis[i - 1] + kDt / (wrist_tau + kDt) * (target - axis[i - 1])).normalized();
  }

  const SensorConditions sc = o.random_sensors ? randomSensorConditions(rng) : o.sensors;
  Trial trial;
  trial.num_objects = n;
  trial.has_orientation = !sc.position_only;
  const double duration = truth.time();
  Vector3d drift = Vector3d::Zero();
  std::vector<int> flicker_left(static_cast<std::size_t>(n), 0);
  std::vector<Vector3d> flicker_offset(static_cast<std::size_t>(n), Vector3d::Zero());
  double last_t = -1e9;
  const double period = 1.0 / sc.rate_hz;
  int goal_changes = 0;
  for (double ts = 0.0; ts <= duration; ts += period) {
    const double idx = ts / kDt;
    const auto i0 = std::min(static_cast<std::size_t>(idx), truth.p.size() - 1);
    const std::size_t i1 = std::min(i0 + 1, truth.p.size() - 1);
    const double w = idx - static_cast<double>(i0);
    drift += Vector3d(rng.normal(), rng.normal(), rng.normal()) * sc.drift_m_per_sqrt_s * std::sqrt(period);
    for (int k = 0; k < n; ++k) {  // flicker evolves with every sample, dropped or not
      auto& left = flicker_left[static_cast<std::size_t>(k)];
      if (left > 0) {
        --left;
      } else if (rng.bernoulli(sc.flicker_probability)) {
        left = 2 + rng.index(7);
        flicker_offset[static_cast<std::size_t>(k)] = unitPerpendicular(Vector3d::UnitZ(), rng) * rng.uniform(0.01, 0.03);
      }
    }
    if (rng.bernoulli(sc.drop_probability)) continue;
    const double stamp = ts + sc.jitter * period * rng.normal();
    if (stamp <= last_t + 1e-6) continue;
    last_t = stamp;
    trial.t.push_back(stamp);
    const Vector3d p = (1 - w) * truth.p[i0] + w * truth.p[i1];
    trial.ee_position.push_back(p + drift + Vector3d(rng.normal(), rng.normal(), rng.normal()) * sc.position_noise_m);
    if (trial.has_orientation) {
      const Vector3d ax = ((1 - w) * axis[i0] + w * axis[i1]).normalized();
      const Vector3d noise_axis = Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
      trial.ee_orientation.push_back(
          (Eigen::Quaterniond(Eigen::AngleAxisd(rng.normal(0.0, sc.orientation_noise_rad), noise_axis)) *
           axisToQuaternion(ax, roll))
              .normalized());
    }
    const int g = truth.goal[i0];
    if (!trial.goal.empty() && trial.goal.back() != g) ++goal_changes;
    trial.goal.push_back(g);
    for (int k = 0; k < n; ++k) {
      Vector3d q = scene.object(k, ts) + Vector3d(rng.normal(), rng.normal(), rng.normal()) * sc.object_noise_m;
      if (flicker_left[static_cast<std::size_t>(k)] > 0) q += flicker_offset[static_cast<std::size_t>(k)];
      trial.object_position.push_back(q);
    }
  }
  trial.setMeta("generator", "intentguide operator families (libs/sim/include/intentguide/sim/families.hpp)");
  trial.setMeta("family", toString(o.family));
  trial.setMeta("seed", std::to_string(seed));
  trial.setMeta("wrist", toString(wrist));
  trial.setMeta("objects_moving", moving ? "true" : "false");
  trial.setMeta("goal_changes", std::to_string(goal_changes));
  trial.setMeta("sensor", fmt::format("rate {:.1f} Hz, jitter {:.2f}, drop {:.3f}, noise {:.1f} mm, drift {:.1f} mm/sqrt(s), "
                                      "orientation {:.1f} deg, objects {:.1f} mm, flicker {:.3f}, position only {}",
                                      sc.rate_hz, sc.jitter, sc.drop_probability, sc.position_noise_m * 1e3,
                                      sc.drift_m_per_sqrt_s * 1e3, sc.orientation_noise_rad * 180 / kPi, sc.object_noise_m * 1e3,
                                      sc.flicker_probability, sc.position_only));
  trial.checkConsistent();
  return trial;
}

std::vector<Trial> generateFamilySuite(const FamilyTrialOptions& options, int count, std::uint64_t batch_seed) {
  std::vector<Trial> out;
  out.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    Trial t = generateFamilyTrial(options, batch_seed * 1000003ULL + static_cast<std::uint64_t>(i) * 7919ULL + 17ULL);
    t.source = fmt::format("{}/{:03d}", toString(options.family), i);
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace intentguide::sim
