// Camera framing without GL: the fitted view holds the box, and the reach box holds the chain.
#include <catch2/catch.hpp>

#include <random>

#include "model/model.hpp"
#include "render/camera.hpp"

using namespace cardan;
using namespace cardan::render;

TEST_CASE("framing: every corner of the box projects inside the image, and the fit is tight") {
  Bounds box;
  box.add(Eigen::Vector3d(-1.0, -0.5, -3.0));
  box.add(Eigen::Vector3d(2.0, 0.8, 0.4));
  for (double az : {-60.0, 0.0, 90.0, 135.0})
    for (double el : {-20.0, 0.0, 18.0, 60.0})
      for (double aspect : {16.0 / 9.0, 1.0, 0.5}) {
        CameraSpec spec;
        spec.azimuth_deg = az;
        spec.elevation_deg = el;
        spec.margin = 1.0;
        const Camera cam = frame_camera(spec, box, aspect);
        const int w = static_cast<int>(720 * aspect), h = 720;
        double max_x = 0, max_y = 0;
        for (int k = 0; k < 8; ++k) {
          const Eigen::Vector3d p((k & 1) ? box.hi.x() : box.lo.x(), (k & 2) ? box.hi.y() : box.lo.y(),
                                  (k & 4) ? box.hi.z() : box.lo.z());
          Eigen::Vector2d px;
          REQUIRE(cam.project(p, w, h, px));
          CHECK(px.x() >= -1e-6 * w);
          CHECK(px.x() <= w * (1 + 1e-9));
          CHECK(px.y() >= -1e-6 * h);
          CHECK(px.y() <= h * (1 + 1e-9));
          max_x = std::max(max_x, std::abs(px.x() - w / 2.0) / (w / 2.0));
          max_y = std::max(max_y, std::abs(px.y() - h / 2.0) / (h / 2.0));
        }
        // Some corner touches the border (margin 1): the camera is not further away than needed.
        CHECK(std::max(max_x, max_y) == Approx(1.0).margin(1e-9));
      }
}

TEST_CASE("framing: the reach box holds every pose of the chain") {
  ModelSpec s;
  s.kinematics = Kinematics::hooke;
  s.links = {LinkSpec{}, LinkSpec{}, LinkSpec{}};
  s.links[1].length = 2.5;
  const Model m = Model::compile(s);
  Style style;
  resolve_style(m, style);
  const Bounds box = reach_bounds(style);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.2, 3.2);
  std::vector<LinkPose> poses;
  for (int k = 0; k < 500; ++k) {
    std::vector<double> q(6);
    for (double& x : q) x = u(rng);
    link_poses(m, q, u(rng), poses);
    for (const LinkPose& p : poses)
      for (const Eigen::Vector3d& x : {p.world_p_joint, p.world_p_end}) {
        CHECK((x.array() >= box.lo.array()).all());
        CHECK((x.array() <= box.hi.array()).all());
      }
  }
}

TEST_CASE("camera: a fixed camera projects its target to the image centre") {
  CameraSpec spec;
  spec.framing = Framing::fixed;
  spec.position = std::array<double, 3>{3, -4, 1};
  spec.target = {0.5, 0.2, -1};
  const Eigen::Vector3d target(0.5, 0.2, -1);
  const Camera cam = frame_camera(spec, Bounds{}, 4.0 / 3.0);
  Eigen::Vector2d px;
  REQUIRE(cam.project(target, 640, 480, px));
  CHECK(px.x() == Approx(320));
  CHECK(px.y() == Approx(240));
  // Up in the world is up in the image.
  REQUIRE(cam.project(target + Eigen::Vector3d(0, 0, 0.1), 640, 480, px));
  CHECK(px.y() < 240);
}
