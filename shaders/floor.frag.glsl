#version 450 core
// Floor grid: antialiased lines every u_spacing metres (a heavier line every fifth), fading
// into the background towards the edge of the square so the floor has no hard border.
in vec2 v_xy;

uniform vec2 u_center;
uniform float u_half;
uniform float u_spacing;
uniform vec3 u_floor_color;
uniform vec3 u_line_color;

out vec4 frag;

// Coverage of grid lines of the given spacing and width (in pixels) at v_xy.
float grid(float spacing, float width_px) {
  vec2 c = v_xy / spacing;
  vec2 w = fwidth(c);
  vec2 d = abs(fract(c - 0.5) - 0.5) / max(w, vec2(1e-6));
  float line = 1.0 - clamp(min(d.x, d.y) - 0.5 * width_px + 0.5, 0.0, 1.0);
  // Fade lines out where they get denser than a few pixels apart (far away).
  float density = clamp(1.5 - 4.0 * max(w.x, w.y), 0.0, 1.0);
  return line * density;
}

void main() {
  float minor = grid(u_spacing, 1.0);
  float major = grid(5.0 * u_spacing, 1.6);
  vec3 c = mix(u_floor_color, u_line_color, max(0.55 * minor, major));
  float r = length(v_xy - u_center) / u_half;
  float alpha = 1.0 - smoothstep(0.55, 1.0, r);
  frag = vec4(c, alpha);
}
