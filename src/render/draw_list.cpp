// Model + state -> draw list. Everything is sized from the chain's reach S = sum L_i, so a
// 2 m chain and the paper's 40 m chain look alike:
//   link i   : a capped cylinder from P_{i+1} to P_i (axis = link z), radius r_i, a stripe
//              along link x that turns with the link's spin about its own axis;
//   joint i  : a hub sphere at P_i and the Cardan cross, two arms along the joint's axes
//              (the arm held by the parent's yoke, and the arm fixed in the link);
//   shaft    : above P_1, along X3; under hooke kinematics it turns with psi = omega t + psi0
//              (its stripe shows the drive), under gimbal it is the fixed post;
//   triads   : link i's frame R_i at P_i, x red, y green, z blue;
//   trails   : the recent positions of each link end P_{i+1}, fading with age.
#include "render/draw_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

namespace cardan::render {

namespace {
// sRGB transfer function, 8-bit component to linear light.
float srgb_to_linear(int c) {
  const double x = c / 255.0;
  return static_cast<float>(x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4));
}

Color mix(Color a, Color b, float w) {
  return {a.r + (b.r - a.r) * w, a.g + (b.g - a.g) * w, a.b + (b.b - a.b) * w};
}

// A frame whose z column is `axis` (unit) and whose x column is as close to `hint` as possible.
Eigen::Matrix3d frame_along(const Eigen::Vector3d& axis, const Eigen::Vector3d& hint) {
  Eigen::Vector3d x = hint - hint.dot(axis) * axis;
  if (x.norm() < 1e-9) x = axis.unitOrthogonal();
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = axis.cross(x);
  R.col(2) = axis;
  return R;
}

const Color kSteel = srgb(92, 96, 104);
const Color kSteelLight = srgb(170, 174, 182);
const Color kMount = srgb(58, 60, 66);
const Color kBackground = srgb(242, 243, 246);
const Color kLabel = srgb(40, 42, 48);
}  // namespace

Color srgb(int r, int g, int b) { return {srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b)}; }

Color link_color(int i) {
  static const Color palette[] = {srgb(230, 120, 40), srgb(40, 110, 200), srgb(60, 160, 80),
                                  srgb(150, 80, 180), srgb(200, 160, 30), srgb(200, 60, 80)};
  const int n = static_cast<int>(sizeof palette / sizeof palette[0]);
  return palette[((i % n) + n) % n];
}

void DrawList::clear() {
  cylinders.clear();
  spheres.clear();
  triads.clear();
  points.clear();
  labels.clear();
  // Polylines keep their point storage: resized, not destroyed, frame to frame.
}

void resolve_style(const Model& model, Style& style) {
  style.reach = 0;
  for (const Link& l : model.link) style.reach += l.length;
  style.link_radius.resize(model.link.size());
  style.link_color.resize(model.link.size());
  for (std::size_t i = 0; i < model.link.size(); ++i) {
    style.link_radius[i] = std::max(model.link[i].radius, 0.018 * style.reach);
    style.link_color[i] = link_color(static_cast<int>(i));
  }
}

Trails::Trails(int links, int capacity)
    : links_(links), capacity_(std::max(capacity, 1)), ring_(static_cast<std::size_t>(links) * capacity_) {}

void Trails::push(const std::vector<LinkPose>& poses) {
  for (int i = 0; i < links_; ++i) ring_[static_cast<std::size_t>(i) * capacity_ + head_] = poses[i].world_p_end;
  head_ = (head_ + 1) % capacity_;
  count_ = std::min(count_ + 1, capacity_);
}

const Eigen::Vector3d& Trails::at(int link, int k) const {
  const int start = (head_ - count_ + capacity_) % capacity_;
  return ring_[static_cast<std::size_t>(link) * capacity_ + (start + k) % capacity_];
}

void build_draw_list(const Model& model, const std::vector<LinkPose>& poses, double t,
                     const Style& style, const Floor& floor, const Trails* trails, DrawList& out) {
  out.clear();
  out.t = t;
  out.background = kBackground;
  out.floor = floor;
  out.floor.enabled = style.floor;
  out.floor.shadows = style.floor && style.shadows;
  const int n = model.links();
  const double S = style.reach;
  const Eigen::Vector3d up(0, 0, 1);

  // Drive shaft and the mount it hangs from.
  const double r1 = style.link_radius[0];
  const double shaft_len = 0.10 * S;
  Eigen::Matrix3d shaft_R = Eigen::Matrix3d::Identity();
  if (model.kinematics == Kinematics::hooke) {
    const double psi = model.drive_angle(t);
    shaft_R << std::cos(psi), -std::sin(psi), 0, std::sin(psi), std::cos(psi), 0, 0, 0, 1;
  }
  const Eigen::Vector3d top = poses[0].world_p_joint;
  out.cylinders.push_back(Cylinder{top, shaft_R, shaft_len, 0.7 * r1, 1, kSteelLight, kSteel,
                                   model.kinematics == Kinematics::hooke ? 1.2 : 0.0, true, Part::shaft, -1});
  out.cylinders.push_back(Cylinder{top + shaft_len * up, Eigen::Matrix3d::Identity(), 0.7 * r1, 3.5 * r1, 1,
                                   kMount, kMount, 0, true, Part::mount, -1});

  for (int i = 0; i < n; ++i) {
    const LinkPose& p = poses[i];
    const double r = style.link_radius[i];
    const double L = model.link[i].length;
    const Color c = style.link_color[i];
    // The link, from its lower end up to its joint (its local +z).
    out.cylinders.push_back(Cylinder{p.world_p_end, p.world_R_link, L, r, 1, c, mix(c, srgb(255, 255, 255), 0.8f),
                                     0.9, true, Part::link, i});
    out.spheres.push_back(Sphere{p.world_p_joint, 1.3 * r, kSteel, true, Part::joint, i});
    if (style.cross) {
      // Each arm is centred on the joint: base at -half along the arm, length 2 half.
      const double half = 2.3 * r, arm_r = 0.45 * r;
      for (const Eigen::Vector3d* a : {&p.cross_axis_outer, &p.cross_axis_inner}) {
        const Eigen::Vector3d axis = a->normalized();
        out.cylinders.push_back(Cylinder{p.world_p_joint - half * axis, frame_along(axis, up), 2 * half, arm_r, 1,
                                         kSteelLight, kSteelLight, 0, false, Part::cross, i});
      }
    }
    if (style.triads) out.triads.push_back(Triad{p.world_p_joint, p.world_R_link, 0.28 * L, 0.22 * r, i});
  }
  const double r_tip = style.link_radius[n - 1];
  out.spheres.push_back(Sphere{poses[n - 1].world_p_end, 1.25 * r_tip, mix(style.link_color[n - 1], kMount, 0.35f), true,
                               Part::tip, n - 1});

  // Trails, oldest point transparent, newest nearly opaque.
  const int m = trails ? trails->size() : 0;
  out.lines.resize(m >= 2 ? n : 0);
  for (int i = 0; i < static_cast<int>(out.lines.size()); ++i) {
    Polyline& line = out.lines[i];
    line.points.resize(m);
    line.alpha.resize(m);
    for (int k = 0; k < m; ++k) {
      line.points[k] = trails->at(i, k);
      line.alpha[k] = 0.85f * static_cast<float>(k + 1) / static_cast<float>(m);
    }
    line.color = style.link_color[i];
    line.width_px = 2.5f;
    line.link = i;
  }

  if (style.labels) {
    char text[64];
    std::snprintf(text, sizeof text, "t = %.2f s", t);
    out.labels.push_back(Label{text, 0.025, 0.035, 26, kLabel});
    // The scene's name is a folder name, not markup: its underscores stay.
    if (!style.title.empty()) out.labels.push_back(Label{style.title, 0.025, 0.035 + 0.045, 18, kLabel, false});
  }
}

}  // namespace cardan::render
