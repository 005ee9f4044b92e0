#version 450 core
// 2D plots: scatter points as GL point sprites of the point's diameter + 2 px (one vertex per
// point: far cheaper than instanced quads on a software rasteriser).
layout(location = 0) in vec2 a_center;   // px, origin top-left, y down

uniform vec2 u_viewport;
uniform float u_half;    // half the drawn diameter + 1, px

void main() {
  gl_PointSize = 2.0 * u_half;
  gl_Position = vec4(a_center.x / u_viewport.x * 2.0 - 1.0, 1.0 - a_center.y / u_viewport.y * 2.0, 0.0, 1.0);
}
