#version 450 core
// 2D plots: one instance per line segment, expanded into a quad that covers the segment's
// capsule (half width + 1 px for the smooth edge). Pixel coordinates: origin top-left, y down.
layout(location = 0) in vec4 a_seg;     // x0, y0, x1, y1 in px
layout(location = 1) in float a_dist;   // arc length at (x0, y0), px (dash phase)

uniform vec2 u_viewport;   // width, height in px
uniform float u_half;      // half the drawn width + 1, px

out vec2 v_local;          // px: along the segment from (x0, y0), across it
flat out float v_length;
flat out float v_dist;

void main() {
  vec2 p0 = a_seg.xy, p1 = a_seg.zw;
  vec2 d = p1 - p0;
  float len = length(d);
  vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  vec2 nrm = vec2(-dir.y, dir.x);
  int id = gl_VertexID;            // triangle strip: 0 (start,-), 1 (end,-), 2 (start,+), 3 (end,+)
  float along = (id & 1) == 1 ? len + u_half : -u_half;
  float across = (id & 2) == 2 ? u_half : -u_half;
  vec2 p = p0 + dir * along + nrm * across;
  v_local = vec2(along, across);
  v_length = len;
  v_dist = a_dist;
  gl_Position = vec4(p.x / u_viewport.x * 2.0 - 1.0, 1.0 - p.y / u_viewport.y * 2.0, 0.0, 1.0);
}
