// The camera of an animation: the scene's [camera] (scene/spec.hpp CameraSpec: framing "run"
// fits the chain's extent over the frames, "reach" the sphere of radius sum L about the top
// joint, "fixed" uses position and target as given) turned into a view and a projection.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/draw_list.hpp"
#include "scene/spec.hpp"


namespace cardan::render {

// An axis-aligned box in the fixed frame, m.
struct Bounds {
  Eigen::Vector3d lo{1e300, 1e300, 1e300};
  Eigen::Vector3d hi{-1e300, -1e300, -1e300};
  void add(const Eigen::Vector3d& p, double pad = 0);
  bool empty() const { return lo.x() > hi.x(); }
};

// The box that holds every possible pose: the sphere of radius sum L (+ drawn radii) about the
// top joint, and the shaft above it.
Bounds reach_bounds(const Style& style);

struct Camera {
  Eigen::Vector3d eye, target, up;   // m
  double fov_y = 0.6;                // rad
  double aspect = 16.0 / 9.0;        // width / height
  double near = 0.1, far = 100;      // m
  Eigen::Matrix4d view() const;
  Eigen::Matrix4d projection() const;
  Eigen::Matrix4d view_proj() const { return projection() * view(); }
  // Pixel coordinates (x right, y down from the top-left corner, pixel centres at +0.5) of a
  // world point in a width x height image; false when it is behind the camera.
  bool project(const Eigen::Vector3d& world, int width, int height, Eigen::Vector2d& pixel) const;
};

// The camera for `spec` that shows `box` (ignored by "fixed"), for an image of this aspect.
Camera frame_camera(const CameraSpec& spec, const Bounds& box, double aspect);

// A floor just below `box`, wide enough to read as ground around the chain.
Floor floor_under(const Bounds& box, double reach);

}  // namespace cardan::render
