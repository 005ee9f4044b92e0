#version 450 core
// u_round = 1 draws points as discs (antialiased edge); lines use the colour as it is.
in vec4 v_color;

uniform int u_round;

out vec4 frag;

// Linear light to the sRGB transfer curve (the render target stores encoded bytes).
vec3 srgb_encode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  float a = v_color.a;
  if (u_round == 1) {
    float r = length(gl_PointCoord - vec2(0.5)) * 2.0;
    float aa = max(fwidth(r), 1e-3);
    a *= 1.0 - smoothstep(1.0 - aa, 1.0, r);
    if (a <= 0.0) discard;
  }
  frag = vec4(srgb_encode(v_color.rgb), a);
}
