#version 450 core
// Floor grid: antialiased lines every u_spacing metres (a heavier line every fifth), fading
// into the background towards the edge so the floor has no hard border. Soft contact shadows
// are computed here, not drawn as geometry: each caster is a segment (a link, the shaft) or a
// point (a joint) seen from straight above, with a radius; the shadow is darkest under the
// caster and its penumbra widens with the caster's height above the floor.
in vec2 v_xy;

uniform vec2 u_center;
uniform float u_half;
uniform float u_spacing;
uniform float u_floor_z;
uniform vec3 u_floor_color;
uniform vec3 u_line_color;
uniform vec3 u_shadow_color;
uniform int u_casters;
uniform vec4 u_caster_a[32];   // xyz: one end, w: radius
uniform vec3 u_caster_b[32];   // xyz: the other end

out vec4 frag;

// Linear light to the sRGB transfer curve (the render target stores encoded bytes).
vec3 srgb_encode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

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

// Shadow strength in [0, 1] at v_xy.
float shadow() {
  float s = 0.0;
  for (int i = 0; i < u_casters; ++i) {
    vec3 a = u_caster_a[i].xyz, b = u_caster_b[i];
    float r = u_caster_a[i].w;
    vec2 ab = b.xy - a.xy;
    float h = clamp(dot(v_xy - a.xy, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    float d = length(v_xy - a.xy - h * ab);
    float height = max(mix(a.z, b.z, h) - u_floor_z, 0.0);
    float soft = r + 0.08 * height;
    float k = 1.0 - smoothstep(r - soft, r + soft, d);
    s = max(s, k * r / (r + 0.04 * height));
  }
  return s;
}

void main() {
  float minor = grid(u_spacing, 1.0);
  float major = grid(5.0 * u_spacing, 1.6);
  vec3 c = mix(u_floor_color, u_line_color, max(0.55 * minor, major));
  c = mix(c, u_shadow_color * (c / u_floor_color), shadow());
  float r = length(v_xy - u_center) / u_half;
  float alpha = 1.0 - smoothstep(0.5, 1.0, r);
  frag = vec4(srgb_encode(c), alpha);
}
