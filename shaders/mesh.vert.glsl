#version 450 core
// Instanced unit meshes (cylinder: radius 1, z from 0 to 1; sphere: radius 1) placed by a
// per-instance frame: world = origin + R * (scale * local), with an optional taper (cone).

layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 i_origin;
layout(location = 3) in vec3 i_rx;        // columns of world_R_instance
layout(location = 4) in vec3 i_ry;
layout(location = 5) in vec3 i_rz;
layout(location = 6) in vec3 i_scale;     // radius x, radius y, length (z)
layout(location = 7) in vec4 i_color;     // linear rgb, a: stripe width (rad, 0 = none)
layout(location = 8) in vec4 i_stripe;    // linear rgb of the stripe, a: top radius / base radius

uniform mat4 u_view_proj;

out vec3 v_world;
out vec3 v_normal;
out vec3 v_local;
flat out vec4 v_color;
flat out vec4 v_stripe;

void main() {
  float taper = i_stripe.a;
  vec3 p = a_pos;
  p.xy *= mix(1.0, taper, clamp(p.z, 0.0, 1.0));
  mat3 R = mat3(i_rx, i_ry, i_rz);
  vec3 world = i_origin + R * (i_scale * p);
  // Normal of the scaled (and tapered) surface: the inverse-transpose of the scale, plus the
  // cone's slope on side vertices (normal.z == 0 there).
  vec3 n = a_normal / i_scale;
  if (a_normal.z == 0.0) n.z += (1.0 - taper) / i_scale.z;
  v_normal = R * n;
  v_local = a_pos;
  v_color = i_color;
  v_stripe = i_stripe;
  v_world = world;
  gl_Position = u_view_proj * vec4(world, 1.0);
}
