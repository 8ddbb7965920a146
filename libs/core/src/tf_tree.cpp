#include "intentguide/core/tf_tree.hpp"

#include <algorithm>
#include <cmath>

namespace intentguide {

int TfTree::find(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].name == name) return static_cast<int>(i);
  return -1;
}

TfTree::Set TfTree::set(std::string_view parent, std::string_view child, const Pose& parent_T_child, double stamp,
                        bool is_static) {
  const auto finite = [](const auto& v) { return v.allFinite(); };
  if (parent.empty() || child.empty() || parent == child) return Set::BadName;
  const Eigen::Vector4d q = parent_T_child.orientation.coeffs();
  if (!finite(parent_T_child.position) || !finite(q) || !std::isfinite(stamp) || std::abs(q.norm() - 1.0) > 1e-3 ||
      parent_T_child.position.norm() > kMaxTranslation)
    return Set::NotFinite;
  int p = find(parent), c = find(child);
  const std::size_t added = (p < 0 ? 1 : 0) + (c < 0 ? 1 : 0);
  if (frames_.size() + added > kMaxFrames) return Set::Full;
  if (c >= 0 && frames_[static_cast<std::size_t>(c)].parent >= 0 && frames_[static_cast<std::size_t>(c)].parent != p)
    return Set::NewParent;
  if (c >= 0 && p >= 0)  // would the edge close a loop? (the parent's chain reaches the child)
    for (int a = p; a >= 0; a = frames_[static_cast<std::size_t>(a)].parent)
      if (a == c) return Set::Loop;
  if (p < 0) {
    frames_.push_back({std::string(parent), -1, Pose{}, 0.0, true});
    p = static_cast<int>(frames_.size()) - 1;
  }
  if (c < 0) {
    frames_.push_back({std::string(child), -1, Pose{}, 0.0, false});
    c = static_cast<int>(frames_.size()) - 1;
  }
  Frame& f = frames_[static_cast<std::size_t>(c)];
  f.parent = p;
  f.parent_T_this = {parent_T_child.position, parent_T_child.orientation.normalized()};
  f.stamp = stamp;
  f.is_static = is_static;
  return Set::Ok;
}

std::optional<TfTree::Lookup> TfTree::lookup(std::string_view target, std::string_view source) const {
  const int t = find(target), s = find(source);
  if (t < 0 || s < 0) return std::nullopt;
  // Each frame's pose in its root's, and the root; the chains are short and loop-free (set()).
  struct Up {
    Pose root_T_this;
    int root{-1};
    bool dynamic{false};  ///< a dynamic edge on the way, the oldest stamped `oldest`
    double oldest{0.0};
  };
  const auto up = [&](int i) {
    Up u;
    u.root = i;
    for (int a = i; frames_[static_cast<std::size_t>(a)].parent >= 0; a = frames_[static_cast<std::size_t>(a)].parent) {
      const Frame& f = frames_[static_cast<std::size_t>(a)];
      u.root_T_this = f.parent_T_this * u.root_T_this;
      if (!f.is_static) {
        u.oldest = u.dynamic ? std::min(u.oldest, f.stamp) : f.stamp;
        u.dynamic = true;
      }
      u.root = f.parent;
    }
    return u;
  };
  const Up ut = up(t), us = up(s);
  if (ut.root != us.root) return std::nullopt;
  Lookup out;
  out.target_T_source = ut.root_T_this.inverse() * us.root_T_this;
  if (ut.dynamic && us.dynamic)
    out.stamp = std::min(ut.oldest, us.oldest);
  else if (ut.dynamic || us.dynamic)
    out.stamp = ut.dynamic ? ut.oldest : us.oldest;
  return out;
}

std::string TfTree::describe(std::size_t most) const {
  std::string out;
  std::size_t shown = 0, edges = 0;
  for (const Frame& f : frames_) {
    if (f.parent < 0) continue;
    ++edges;
    if (shown == most) continue;
    if (shown++) out += ", ";
    out += f.name + " <- " + frames_[static_cast<std::size_t>(f.parent)].name;
  }
  if (edges > shown) out += ", ... (" + std::to_string(edges - shown) + " more)";
  return edges ? out : "none";
}

const char* toString(TfTree::Set s) noexcept {
  switch (s) {
    case TfTree::Set::Ok: return "ok";
    case TfTree::Set::Full: return "too many frames";
    case TfTree::Set::Loop: return "the transform would close a loop";
    case TfTree::Set::BadName: return "empty frame name, or a frame its own parent";
    case TfTree::Set::NotFinite: return "not a finite transform (at most 1e6 m) with a unit quaternion";
    case TfTree::Set::NewParent: return "the child frame already has another parent";
  }
  return "?";
}

}  // namespace intentguide
