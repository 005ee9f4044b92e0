#version 450 core
// 2D plots: an image over u_rect in px (origin top-left, y down); v_texel runs over the image's
// texels, 0 at its top-left corner, to its size at the far corner: an image of the rectangle's
// size is placed pixel for pixel (texel (i, j) covers pixel (x + i, y + j)), another stretched.
uniform vec2 u_viewport;
uniform vec4 u_rect;       // x0, y0, x1, y1
uniform sampler2D u_image;

out vec2 v_texel;

void main() {
  int id = gl_VertexID;
  vec2 f = vec2((id & 1) == 1 ? 1.0 : 0.0, (id & 2) == 2 ? 1.0 : 0.0);
  vec2 p = mix(u_rect.xy, u_rect.zw, f);
  v_texel = vec2(textureSize(u_image, 0)) * f;
  gl_Position = vec4(p.x / u_viewport.x * 2.0 - 1.0, 1.0 - p.y / u_viewport.y * 2.0, 0.0, 1.0);
}
