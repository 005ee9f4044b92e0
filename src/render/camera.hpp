// The camera of a scene's [camera] table, and the framing that keeps the chain in view.
//
//   [camera]
//   framing  = "run"        # "run": fit the chain's extent over the frames (a pre-pass of the
//                           #   simulation); "reach": fit the sphere of radius sum L about the
//                           #   top joint, which holds the chain at any time; "fixed": use
//                           #   position and target as given. Default: "fixed" when position
//                           #   is given, else "run".
//   position = [x, y, z]    # m; with "run"/"reach" only its direction from target counts
//   target   = [x, y, z]    # m; "fixed" only (the framings aim at the fitted centre)
//   azimuth_deg   = -60     # view direction when no position is given: from +X towards +Y
//   elevation_deg = 18      #   and up from the horizontal
//   up       = [0, 0, 1]
//   fov_deg  = 35           # vertical field of view
//   margin   = 1.04         # >= 1: room left around the fitted extent
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/draw_list.hpp"

namespace cardan {
class TableReader;
}

namespace cardan::render {

struct CameraSpec {
  std::string framing = "run";            // "run", "reach" or "fixed"
  std::optional<Eigen::Vector3d> position;// m
  Eigen::Vector3d target{0, 0, 0};        // m
  double azimuth_deg = -60;
  double elevation_deg = 18;
  Eigen::Vector3d up{0, 0, 1};
  double fov_deg = 35;                    // vertical
  double margin = 1.04;
};

// Reads a [camera] table (every key optional); errors name file, line and key.
CameraSpec read_camera(TableReader& table);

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
