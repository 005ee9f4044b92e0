#version 450 core
// Glyph coverage fetched texel for texel (no filtering), mapped as in plot_line.frag.
in vec2 v_texel;
flat in vec4 v_uv;

uniform sampler2D u_atlas;   // R8 coverage
uniform float u_srgb_target; // 1: the target encodes sRGB and blends in linear light
uniform vec4 u_color;        // linear rgb, alpha

out vec4 frag;

float coverage_alpha(float c) {
  float x = 1.0 - c;
  float lin = x <= 0.04045 ? x / 12.92 : pow((x + 0.055) / 1.055, 2.4);
  return 1.0 - lin;
}

void main() {
  ivec2 t = ivec2(floor(clamp(v_texel, v_uv.xy, v_uv.xy + v_uv.zw - vec2(0.5))));
  float c = texelFetch(u_atlas, t, 0).r;
  if (c <= 0.0) discard;
  frag = vec4(u_color.rgb, u_color.a * (u_srgb_target > 0.5 ? coverage_alpha(c) : c));
}
