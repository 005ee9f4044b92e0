#version 450 core
// Soft contact shadows on the floor, one instanced quad per caster: the caster (a segment for
// a link or the shaft, a point for a joint) seen from straight above, its quad grown by the
// radius plus the penumbra, so only the pixels near a shadow are shaded.
layout(location = 0) in vec2 a_corner;   // (-1, -1) .. (1, 1)
layout(location = 1) in vec4 i_a;        // xyz: one end, w: radius
layout(location = 2) in vec3 i_b;        // xyz: the other end

uniform mat4 u_view_proj;
uniform float u_floor_z;

out vec2 v_xy;
flat out vec4 v_a;
flat out vec3 v_b;

// Penumbra half-width: the caster's radius plus a share of its height above the floor.
float soft(float r, float z) { return r + 0.08 * max(z - u_floor_z, 0.0); }

void main() {
  float r = i_a.w;
  float grow = r + max(soft(r, i_a.z), soft(r, i_b.z));
  vec2 lo = min(i_a.xy, i_b.xy) - vec2(grow), hi = max(i_a.xy, i_b.xy) + vec2(grow);
  v_xy = mix(lo, hi, 0.5 * a_corner + 0.5);
  v_a = i_a;
  v_b = i_b;
  gl_Position = u_view_proj * vec4(v_xy, u_floor_z, 1.0);
}
