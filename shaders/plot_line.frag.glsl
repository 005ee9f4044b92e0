#version 450 core
// Distance to the segment (round caps) -> coverage over a 1 px ramp; dashes cut by arc length.
in vec2 v_local;
flat in float v_length;
flat in float v_dist;

uniform float u_width;       // drawn width, px (>= 1; thinner lines fade through u_color.a)
uniform vec4 u_color;        // sRGB rgb, alpha (straight)
uniform vec4 u_clip;         // x0, y0, x1, y1 in px (y down)
uniform vec2 u_viewport;
uniform vec4 u_dash;         // on, off, on, off in px
uniform float u_dash_total;  // 0: solid

out vec4 frag;

void main() {
  vec2 px = vec2(gl_FragCoord.x, u_viewport.y - gl_FragCoord.y);
  if (px.x < u_clip.x || px.y < u_clip.y || px.x > u_clip.z || px.y > u_clip.w) discard;
  float s = v_local.x, t = v_local.y;
  float dist = s < 0.0 ? length(vec2(s, t)) : (s > v_length ? length(vec2(s - v_length, t)) : abs(t));
  float c = clamp(0.5 * u_width + 0.5 - dist, 0.0, 1.0);
  if (u_dash_total > 0.0) {
    float m = mod(v_dist + clamp(s, 0.0, v_length), u_dash_total);
    bool on = m < u_dash.x || (m >= u_dash.x + u_dash.y && m < u_dash.x + u_dash.y + u_dash.z);
    if (!on) discard;
  }
  if (c <= 0.0) discard;
  frag = vec4(u_color.rgb, u_color.a * c);
}
