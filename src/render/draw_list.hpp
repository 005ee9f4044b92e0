// The draw list: plain data between physics and GL (MuJoCo's mjvGeom in spirit). It is built
// from a Model, a state q and a time t, holds no GL and is drawn by render/renderer.hpp.
//
// Geometry is in the fixed frame (X3 up), in metres. Colours are linear-light RGB in [0, 1].
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/model.hpp"

namespace cardan::render {

struct Color {
  float r = 0, g = 0, b = 0;   // linear light
};

// Linear-light colour from 8-bit sRGB components (the way colours are usually written down).
Color srgb(int r, int g, int b);

// What a primitive belongs to, so tests and styles can find it.
enum class Part : std::uint8_t { link, shaft, mount, joint, cross, tip, triad, marker };

// A capped cylinder (or a cone when top_ratio < 1): bottom cap centred at `base`, axis along
// world_R.col(2), `length` long. world_R.col(0) is where the spin stripe sits.
struct Cylinder {
  Eigen::Vector3d base;            // m
  Eigen::Matrix3d world_R;         // columns: stripe direction, second radial axis, axis
  double length = 1;               // m
  double radius = 0.05;            // m, at the base
  double top_ratio = 1;            // radius at the top / radius at the base (0: cone)
  Color color;
  Color stripe_color;
  double stripe_width = 0;         // rad of the circumference; 0: no stripe
  bool casts_shadow = true;
  Part part = Part::link;
  int link = -1;                   // 0-based link it belongs to, -1 for none
};

struct Sphere {
  Eigen::Vector3d center;          // m
  double radius = 0.05;            // m
  Color color;
  bool casts_shadow = true;
  Part part = Part::joint;
  int link = -1;
};

// Red, green and blue arrows along the columns of world_R, from `origin`.
struct Triad {
  Eigen::Vector3d origin;          // m
  Eigen::Matrix3d world_R;         // the frame drawn
  double length = 0.2;             // m, arrow length
  double radius = 0.01;            // m, shaft radius
  int link = -1;
};

// A polyline with one alpha per point (trails fade from old to new).
struct Polyline {
  std::vector<Eigen::Vector3d> points;   // m
  std::vector<float> alpha;              // one per point, 0..1
  Color color;
  float width_px = 2;                    // at 720 lines; scaled with the image height
  int link = -1;
};

struct Point {
  Eigen::Vector3d position;        // m
  Color color;
  float size_px = 6;               // at 720 lines
};

// Text in image space: (x, y) as fractions of the width and height from the top-left corner of
// the text's box, whose baseline is size_px below it. `text` is label markup (text/text.hpp:
// \omega = 0.5, phi_1) unless `markup` is false, when it is drawn as is (names: "paper_fig2").
struct Label {
  std::string text;
  double x = 0.02, y = 0.04;
  float size_px = 20;              // at 720 lines
  Color color;
  bool markup = true;
};

// A horizontal floor with a grid, fading out towards its edge.
struct Floor {
  bool enabled = true;
  double z = -1;                   // m, height of the floor
  Eigen::Vector2d center{0, 0};    // m
  double half_size = 2;            // m
  double spacing = 0.1;            // m between minor grid lines
  Color color;
  Color line_color;
  Color shadow_color;              // what a shadow darkens the floor to
  bool shadows = true;             // vertical planar shadows of the shadow casters
};

struct DrawList {
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;
  std::vector<Triad> triads;
  std::vector<Polyline> lines;
  std::vector<Point> points;
  std::vector<Label> labels;
  Floor floor;
  Color background;
  double t = 0;                    // s, the time shown

  // Empties the lists, keeping their storage (and that of the polylines) for the next frame.
  void clear();
};

// How the chain is drawn. Sizes are absolute (m) after resolve_style().
struct Style {
  bool triads = true;              // each link's frame at its joint
  bool cross = true;               // the Cardan cross at each joint
  bool floor = true;
  bool shadows = true;
  bool labels = true;              // time (and scene name) in the corner
  double trail_seconds = 1.5;      // fading trail of each link end; 0: none
  std::string title;               // drawn under the time when labels are on
  // Filled by resolve_style from the model: a drawn radius per link, at least a fraction of
  // the chain's reach so that thin links (the paper's r = 0.1 m on L = 20 m) stay visible.
  std::vector<double> link_radius; // m
  double reach = 1;                // m, sum of link lengths
  std::vector<Color> link_color;
};

// The palette colour of link i (0-based), cycling.
Color link_color(int i);

// Fills the model-derived sizes and colours of `style`.
void resolve_style(const Model& model, Style& style);

// The ends of each link over the last trail_seconds, oldest first; fed once per frame.
class Trails {
 public:
  // `capacity` points per link (trail_seconds * fps + 1).
  Trails(int links, int capacity);
  void push(const std::vector<LinkPose>& poses);
  int size() const { return count_; }
  // Point k (0 = oldest) of link i's end.
  const Eigen::Vector3d& at(int link, int k) const;
  int capacity() const { return capacity_; }

 private:
  int links_, capacity_, count_ = 0, head_ = 0;   // head_: where the next point goes
  std::vector<Eigen::Vector3d> ring_;             // links_ * capacity_
};

// Builds the draw list of the chain at (q, t) from already computed poses; `trails` may be
// null. The floor (height, extent, grid) is given by the caller (see camera.hpp Framing).
void build_draw_list(const Model& model, const std::vector<LinkPose>& poses, double t,
                     const Style& style, const Floor& floor, const Trails* trails, DrawList& out);

}  // namespace cardan::render
