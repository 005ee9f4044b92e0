#version 450 core
// Glyph coverage from a single-channel atlas, as alpha over the frame.
in vec2 v_uv;

uniform sampler2D u_atlas;
uniform vec3 u_color;      // linear rgb

out vec4 frag;

// Linear light to the sRGB transfer curve (the render target stores encoded bytes).
vec3 srgb_encode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  float a = texture(u_atlas, v_uv).r;
  if (a <= 0.0) discard;
  frag = vec4(srgb_encode(u_color), a);
}
