#version 450 core
// A horizontal square at height u_floor_z, centred on u_center, half-size u_half.
layout(location = 0) in vec2 a_corner;   // (-1, -1) .. (1, 1)

uniform mat4 u_view_proj;
uniform vec2 u_center;
uniform float u_half;
uniform float u_floor_z;

out vec2 v_xy;

void main() {
  v_xy = u_center + u_half * a_corner;
  gl_Position = u_view_proj * vec4(v_xy, u_floor_z, 1.0);
}
