#version 450 core
// Floor grid: antialiased lines every u_spacing metres (a heavier line every fifth), fading
// into the background towards the edge so the floor has no hard border. Shadows are drawn on
// top by shadow.frag.
in vec2 v_xy;

uniform vec2 u_center;
uniform float u_half;
uniform float u_spacing;
uniform vec3 u_floor_color;
uniform vec3 u_line_color;

out vec4 frag;

// Linear light to the sRGB transfer curve (the render target stores encoded bytes).
vec3 srgb_encode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

// Coverage of the minor (x) and major (y) grid lines at v_xy; lines are about 1 and 1.6 pixels
// wide and fade out where they crowd closer than a few pixels (far away).
vec2 grid() {
  vec2 c = v_xy / u_spacing;
  vec2 w = max(fwidth(c), vec2(1e-6));
  vec2 minor = abs(fract(c - 0.5) - 0.5) / w;
  vec2 major = abs(fract(0.2 * c - 0.5) - 0.5) / (0.2 * w);
  float density = clamp(1.5 - 4.0 * max(w.x, w.y), 0.0, 1.0);
  return vec2(1.0 - clamp(min(minor.x, minor.y), 0.0, 1.0),
              1.0 - clamp(min(major.x, major.y) - 0.3, 0.0, 1.0)) * vec2(density, clamp(density * 4.0, 0.0, 1.0));
}

void main() {
  vec2 g = grid();   // before the discard: derivatives need every pixel of the quad
  float r = length(v_xy - u_center) / u_half;
  float alpha = 1.0 - smoothstep(0.5, 1.0, r);
  if (alpha <= 0.0) discard;
  vec3 c = mix(u_floor_color, u_line_color, max(0.55 * g.x, g.y));
  frag = vec4(srgb_encode(c), alpha);
}
