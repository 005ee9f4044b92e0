#version 450 core
// The image's texel under the pixel, fetched as it is (no filtering): sRGB, straight alpha.
in vec2 v_texel;

uniform sampler2D u_image;   // RGBA8, row 0 the top row

out vec4 frag;

void main() {
  ivec2 size = textureSize(u_image, 0);
  vec4 c = texelFetch(u_image, clamp(ivec2(floor(v_texel)), ivec2(0), size - 1), 0);
  if (c.a <= 0.0) discard;
  frag = c;
}
