// The draw list on its own, without GL: what is in it and where, against the kinematics of
// docs/model.md written out independently here.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "model/model.hpp"
#include "render/camera.hpp"
#include "render/draw_list.hpp"

using namespace cardan;
using namespace cardan::render;

namespace {
Model chain(Kinematics k, int n, double omega = 0.7) {
  ModelSpec s;
  s.kinematics = k;
  s.omega = omega;
  s.psi0 = 0.3;
  for (int i = 0; i < n; ++i) {
    LinkSpec l;
    l.length = 1.0 + 0.5 * i;
    l.com = 0.5 * l.length;
    l.inertia = {0.1, 0.1, 0.01};
    s.links.push_back(l);
  }
  return Model::compile(s);
}

int count_part(const DrawList& d, Part p) {
  int n = 0;
  for (const Cylinder& c : d.cylinders) n += c.part == p;
  for (const Sphere& s : d.spheres) n += s.part == p;
  return n;
}

const Cylinder& find_link(const DrawList& d, int i) {
  for (const Cylinder& c : d.cylinders)
    if (c.part == Part::link && c.link == i) return c;
  throw std::runtime_error("no link cylinder");
}
}  // namespace

TEST_CASE("draw list: one primitive set per link, the shaft and the tip") {
  for (int n : {1, 2, 3}) {
    const Model m = chain(Kinematics::gimbal, n);
    Style style;
    style.title = "scene";
    resolve_style(m, style);
    std::vector<double> q(2 * n, 0.2);
    std::vector<LinkPose> poses;
    link_poses(m, q, 0.5, poses);
    Trails trails(n, 10);
    for (int k = 0; k < 4; ++k) trails.push(poses);
    DrawList d;
    build_draw_list(m, poses, 0.5, style, floor_under(reach_bounds(style), style.reach), &trails, d);
    CHECK(count_part(d, Part::link) == n);
    CHECK(count_part(d, Part::cross) == 2 * n);
    CHECK(count_part(d, Part::joint) == n);
    CHECK(count_part(d, Part::shaft) == 1);
    CHECK(count_part(d, Part::mount) == 1);
    CHECK(count_part(d, Part::tip) == 1);
    CHECK(d.triads.size() == static_cast<std::size_t>(n));
    CHECK(d.lines.size() == static_cast<std::size_t>(n));
    CHECK(d.labels.size() == 2);
    CHECK(d.labels[0].text == "t = 0.50 s");

    style.triads = style.cross = style.labels = false;
    build_draw_list(m, poses, 0.5, style, Floor{}, nullptr, d);
    CHECK(d.triads.empty());
    CHECK(count_part(d, Part::cross) == 0);
    CHECK(d.labels.empty());
    CHECK(d.lines.empty());
  }
}

TEST_CASE("draw list: one gimbal link lies along the third column of docs/model.md's Eq. (1)") {
  const Model m = chain(Kinematics::gimbal, 1);
  Style style;
  resolve_style(m, style);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int k = 0; k < 20; ++k) {
    const double phi = u(rng), theta = u(rng), t = 0.1 * k;
    const double q[2] = {phi, theta};
    std::vector<LinkPose> poses;
    link_poses(m, q, t, poses);
    DrawList d;
    build_draw_list(m, poses, t, style, Floor{}, nullptr, d);
    const Eigen::Vector3d z(std::cos(phi) * std::sin(theta), -std::sin(phi), std::cos(phi) * std::cos(theta));
    const Cylinder& c = find_link(d, 0);
    // Bottom cap at P_2 = -L z, axis towards the joint at the origin.
    CHECK((c.base - (-1.0 * z)).norm() < 1e-12);
    CHECK((c.world_R.col(2) - z).norm() < 1e-12);
    CHECK(c.length == Approx(1.0));
    CHECK(c.radius >= m.link[0].radius);
    // The spin stripe turns with psi = omega t + psi0 about the link axis: the link's x axis is
    // R = Ry(theta) Rx(phi) Rz(psi) applied to x.
    const double psi = 0.7 * t + 0.3;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ())).toRotationMatrix();
    CHECK((c.world_R.col(0) - R.col(0)).norm() < 1e-12);
    CHECK((d.triads[0].world_R - R).norm() < 1e-12);
  }
}

TEST_CASE("draw list: the links join end to end and the Cardan cross arms are perpendicular") {
  for (Kinematics k : {Kinematics::gimbal, Kinematics::hooke}) {
    const Model m = chain(k, 3);
    Style style;
    resolve_style(m, style);
    const double q[6] = {0.3, -0.4, 0.5, 0.2, -0.7, 0.9};
    std::vector<LinkPose> poses;
    link_poses(m, q, 1.3, poses);
    DrawList d;
    build_draw_list(m, poses, 1.3, style, Floor{}, nullptr, d);
    Eigen::Vector3d joint = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      const Cylinder& c = find_link(d, i);
      CHECK((c.base + c.length * c.world_R.col(2) - joint).norm() < 1e-12);
      joint = c.base;
    }
    for (int i = 0; i < 3; ++i) {
      std::vector<const Cylinder*> arms;
      for (const Cylinder& c : d.cylinders)
        if (c.part == Part::cross && c.link == i) arms.push_back(&c);
      REQUIRE(arms.size() == 2);
      CHECK(std::abs(arms[0]->world_R.col(2).dot(arms[1]->world_R.col(2))) < 1e-12);
      for (const Cylinder* a : arms)   // centred on the joint
        CHECK((a->base + 0.5 * a->length * a->world_R.col(2) - poses[i].world_p_joint).norm() < 1e-12);
    }
  }
}

TEST_CASE("draw list: the hooke drive shaft turns with psi, the gimbal post does not") {
  const Model h = chain(Kinematics::hooke, 1), g = chain(Kinematics::gimbal, 1);
  for (double t : {0.0, 0.4, 2.0}) {
    const double q[2] = {0.1, 0.2};
    for (const Model* m : {&h, &g}) {
      Style style;
      resolve_style(*m, style);
      std::vector<LinkPose> poses;
      link_poses(*m, q, t, poses);
      DrawList d;
      build_draw_list(*m, poses, t, style, Floor{}, nullptr, d);
      const Cylinder* shaft = nullptr;
      for (const Cylinder& c : d.cylinders)
        if (c.part == Part::shaft) shaft = &c;
      REQUIRE(shaft);
      CHECK((shaft->world_R.col(2) - Eigen::Vector3d::UnitZ()).norm() < 1e-15);
      const double psi = m == &h ? 0.7 * t + 0.3 : 0.0;
      CHECK((shaft->world_R.col(0) - Eigen::Vector3d(std::cos(psi), std::sin(psi), 0)).norm() < 1e-12);
    }
  }
}

TEST_CASE("trails keep the last points of each link end, oldest first, fading in") {
  const Model m = chain(Kinematics::gimbal, 2);
  Trails trails(2, 5);
  std::vector<LinkPose> poses;
  std::vector<std::vector<Eigen::Vector3d>> ends;
  for (int k = 0; k < 9; ++k) {
    const double q[4] = {0.1 * k, 0.05 * k, -0.1 * k, 0.02 * k};
    link_poses(m, q, 0, poses);
    trails.push(poses);
    ends.push_back({poses[0].world_p_end, poses[1].world_p_end});
  }
  REQUIRE(trails.size() == 5);
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 5; ++k) CHECK((trails.at(i, k) - ends[4 + k][i]).norm() == 0);
  Style style;
  resolve_style(m, style);
  DrawList d;
  build_draw_list(m, poses, 0, style, Floor{}, &trails, d);
  REQUIRE(d.lines.size() == 2);
  CHECK(d.lines[1].points.back() == poses[1].world_p_end);
  for (std::size_t k = 1; k < d.lines[1].alpha.size(); ++k) CHECK(d.lines[1].alpha[k] > d.lines[1].alpha[k - 1]);
}
