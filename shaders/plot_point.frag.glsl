#version 450 core
// A disc with a 1 px smooth edge.
uniform float u_diameter;   // px (>= 1; smaller points fade through u_color.a)
uniform float u_half;       // half the sprite size, px
uniform vec4 u_color;       // sRGB rgb, alpha (straight)
uniform vec4 u_clip;        // x0, y0, x1, y1 in px (y down)
uniform vec2 u_viewport;

out vec4 frag;

void main() {
  vec2 px = vec2(gl_FragCoord.x, u_viewport.y - gl_FragCoord.y);
  if (px.x < u_clip.x || px.y < u_clip.y || px.x > u_clip.z || px.y > u_clip.w) discard;
  vec2 local = (gl_PointCoord - vec2(0.5)) * (2.0 * u_half);
  float c = clamp(0.5 * u_diameter + 0.5 - length(local), 0.0, 1.0);
  if (c <= 0.0) discard;
  frag = vec4(u_color.rgb, u_color.a * c);
}
