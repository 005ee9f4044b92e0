#version 450 core
// Blinn-Phong with a key light, a fill light and a sky/ground ambient, in linear light,
// encoded to sRGB on output. A stripe around the local +x direction makes spin visible.

in vec3 v_world;
in vec3 v_normal;
in vec3 v_local;
flat in vec4 v_color;
flat in vec4 v_stripe;

uniform vec3 u_eye;
uniform vec3 u_key_dir;      // towards the key light, unit
uniform vec3 u_fill_dir;     // towards the fill light, unit

out vec4 frag;

// Linear light to the sRGB transfer curve (the render target stores encoded bytes).
vec3 srgb_encode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  vec3 base = v_color.rgb;
  float width = v_color.a;
  if (width > 0.0) {
    float a = atan(v_local.y, v_local.x);
    // Clamped: on thin links the 2x2 pixel quad straddles the silhouette, where the
    // extrapolated angle jumps and an unclamped fwidth would smear the stripe into dashes.
    float aa = clamp(fwidth(a), 1e-4, 0.15);
    float inside = 1.0 - smoothstep(-aa, aa, abs(a) - 0.5 * width);
    base = mix(base, v_stripe.rgb, inside);
  }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(u_eye - v_world);
  float key = max(dot(n, u_key_dir), 0.0);
  float fill = max(dot(n, u_fill_dir), 0.0);
  float sky = 0.5 + 0.5 * n.z;
  vec3 ambient = mix(vec3(0.16, 0.15, 0.14), vec3(0.32, 0.34, 0.38), sky);
  vec3 h = normalize(u_key_dir + v);
  float spec = pow(max(dot(n, h), 0.0), 48.0) * step(0.0, dot(n, u_key_dir));
  // A little rim light keeps thin links, seen mostly edge-on, from going dark.
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0);
  vec3 c = base * (ambient + 0.9 * key + 0.3 * fill + 0.25 * rim) + vec3(0.3) * spec;
  frag = vec4(srgb_encode(c), 1.0);
}
