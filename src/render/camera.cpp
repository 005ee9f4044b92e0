// Camera maths: right-handed look-at view, OpenGL perspective (clip z in [-w, w]).
//
// Fitting a box: with the view direction fixed (unit f from eye to target, right r, up u),
// target c = box centre and the eye at c - d f, a corner p projects inside the image when
//   |(p - c).r| <= tan(fov_x / 2) (d + (p - c).f)   and   |(p - c).u| <= tan(fov_y / 2) (d + (p - c).f),
// so d = max over the 8 corners of  |(p-c).r| / tan(fov_x/2) - (p-c).f  and the same for u,
// times the margin. This is exact for the box, and the box holds the chain.
#include "render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>


namespace cardan::render {

namespace {
constexpr double deg = std::numbers::pi / 180.0;
Eigen::Vector3d vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }
}  // namespace

void Bounds::add(const Eigen::Vector3d& p, double pad) {
  lo = lo.cwiseMin(p - Eigen::Vector3d::Constant(pad));
  hi = hi.cwiseMax(p + Eigen::Vector3d::Constant(pad));
}

Bounds reach_bounds(const Style& style) {
  Bounds b;
  const double r = *std::max_element(style.link_radius.begin(), style.link_radius.end());
  const double R = style.reach + 2 * r;
  b.add(Eigen::Vector3d(-R, -R, -R));
  b.add(Eigen::Vector3d(R, R, std::max(R, 0.12 * style.reach)));
  return b;
}

Eigen::Matrix4d Camera::view() const {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d r = f.cross(up).normalized();
  const Eigen::Vector3d u = r.cross(f);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = r.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -r.dot(eye);
  V(1, 3) = -u.dot(eye);
  V(2, 3) = f.dot(eye);
  return V;
}

Eigen::Matrix4d Camera::projection() const {
  const double t = 1.0 / std::tan(fov_y / 2);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = t / aspect;
  P(1, 1) = t;
  P(2, 2) = (far + near) / (near - far);
  P(2, 3) = 2 * far * near / (near - far);
  P(3, 2) = -1;
  return P;
}

bool Camera::project(const Eigen::Vector3d& world, int width, int height, Eigen::Vector2d& pixel) const {
  const Eigen::Vector4d c = view_proj() * Eigen::Vector4d(world.x(), world.y(), world.z(), 1.0);
  if (c.w() <= 0) return false;
  const double x = c.x() / c.w(), y = c.y() / c.w();
  pixel = Eigen::Vector2d((x + 1) / 2 * width, (1 - y) / 2 * height);
  return true;
}

Camera frame_camera(const CameraSpec& spec, const Bounds& box, double aspect) {
  Camera cam;
  cam.up = vec(spec.up).normalized();
  cam.fov_y = spec.fov_deg * deg;
  cam.aspect = aspect;
  if (spec.framing == Framing::fixed) {
    cam.eye = vec(*spec.position);
    cam.target = vec(spec.target);
  } else {
    Eigen::Vector3d back;   // from target towards the eye
    if (spec.position) {
      back = (vec(*spec.position) - vec(spec.target)).normalized();
    } else {
      const double az = spec.azimuth_deg * deg, el = spec.elevation_deg * deg;
      back = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
    const Eigen::Vector3d f = -back;
    const Eigen::Vector3d r = f.cross(cam.up).normalized();
    const Eigen::Vector3d u = r.cross(f);
    const Eigen::Vector3d c = (box.lo + box.hi) / 2;
    const double ty = std::tan(cam.fov_y / 2), tx = ty * aspect;
    double d = 0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p((k & 1) ? box.hi.x() : box.lo.x(), (k & 2) ? box.hi.y() : box.lo.y(),
                              (k & 4) ? box.hi.z() : box.lo.z());
      const Eigen::Vector3d q = p - c;
      d = std::max({d, std::abs(q.dot(r)) / tx - q.dot(f), std::abs(q.dot(u)) / ty - q.dot(f)});
    }
    d *= spec.margin;
    cam.target = c;
    cam.eye = c - d * f;
  }
  // Depth range from the box (with room for the floor and its fade-out), never through the eye.
  const double dist = (cam.target - cam.eye).norm();
  const double size = box.empty() ? dist : (box.hi - box.lo).norm();
  cam.near = std::max(dist - 2.0 * size, 1e-3 * dist);
  cam.far = dist + 3.0 * size;
  return cam;
}

Floor floor_under(const Bounds& box, double reach) {
  Floor f;
  const double height = box.hi.z() - box.lo.z();
  f.z = box.lo.z() - 0.06 * std::max(height, 0.1 * reach);
  f.center = Eigen::Vector2d((box.lo.x() + box.hi.x()) / 2, (box.lo.y() + box.hi.y()) / 2);
  const double span = std::max(box.hi.x() - box.lo.x(), box.hi.y() - box.lo.y());
  // Small enough to keep the floor's (costly, on llvmpipe) pixels few, large enough to read as ground.
  f.half_size = 0.75 * span + 0.4 * reach;
  // Grid spacing: a round number near reach / 8 (1, 2 or 5 times a power of ten).
  const double raw = reach / 8;
  const double p10 = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p10;
  f.spacing = (m < 1.5 ? 1 : m < 3.5 ? 2 : 5) * p10;
  f.color = srgb(226, 228, 233);
  f.line_color = srgb(188, 192, 200);
  f.shadow_color = srgb(196, 198, 204);
  return f;
}

}  // namespace cardan::render
