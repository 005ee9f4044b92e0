#version 450 core
// Glyph coverage fetched texel for texel (no filtering).
in vec2 v_texel;
flat in vec4 v_uv;

uniform sampler2D u_atlas;   // R8 coverage
uniform vec4 u_color;        // sRGB rgb, alpha (straight)

out vec4 frag;

void main() {
  ivec2 t = ivec2(floor(clamp(v_texel, v_uv.xy, v_uv.xy + v_uv.zw - vec2(0.5))));
  float c = texelFetch(u_atlas, t, 0).r;
  if (c <= 0.0) discard;
  frag = vec4(u_color.rgb, u_color.a * c);
}
