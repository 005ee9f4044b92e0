#version 450 core
// 2D plots: a filled axis-aligned rectangle given in px (origin top-left, y down).
uniform vec2 u_viewport;
uniform vec4 u_rect;       // x0, y0, x1, y1

void main() {
  int id = gl_VertexID;
  vec2 p = vec2((id & 1) == 1 ? u_rect.z : u_rect.x, (id & 2) == 2 ? u_rect.w : u_rect.y);
  gl_Position = vec4(p.x / u_viewport.x * 2.0 - 1.0, 1.0 - p.y / u_viewport.y * 2.0, 0.0, 1.0);
}
