#version 450 core
// Glyph coverage from a single-channel atlas, as alpha over the frame.
in vec2 v_uv;

uniform sampler2D u_atlas;
uniform vec3 u_color;      // linear rgb

out vec4 frag;

void main() {
  float a = texture(u_atlas, v_uv).r;
  if (a <= 0.0) discard;
  frag = vec4(u_color, a);
}
