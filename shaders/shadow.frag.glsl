#version 450 core
// The shadow of one caster: darkest under it, a penumbra that widens and fades with height.
// Drawn with glBlendEquation(GL_MIN) over the floor, so overlapping shadows do not darken
// twice and the darker grid lines stay as they are.
in vec2 v_xy;
flat in vec4 v_a;
flat in vec3 v_b;

uniform float u_floor_z;
uniform vec3 u_floor_color;    // linear
uniform vec3 u_shadow_color;   // linear: the floor colour under a full shadow

out vec4 frag;

// Linear light to the sRGB transfer curve (the render target stores encoded bytes).
vec3 srgb_encode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  float r = v_a.w;
  vec2 ab = v_b.xy - v_a.xy;
  float h = clamp(dot(v_xy - v_a.xy, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
  float d = length(v_xy - v_a.xy - h * ab);
  float height = max(mix(v_a.z, v_b.z, h) - u_floor_z, 0.0);
  float soft = r + 0.08 * height;
  float k = (1.0 - smoothstep(r - soft, r + soft, d)) * r / (r + 0.04 * height);
  if (k <= 0.002) discard;
  frag = vec4(srgb_encode(mix(u_floor_color, u_shadow_color, k)), 1.0);
}
