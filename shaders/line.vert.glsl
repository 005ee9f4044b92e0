#version 450 core
// Polylines and points in world space with a colour and alpha per vertex.
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;    // linear rgb, alpha

uniform mat4 u_view_proj;
uniform float u_point_size;

out vec4 v_color;

void main() {
  v_color = a_color;
  gl_PointSize = u_point_size;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
