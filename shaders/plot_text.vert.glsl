#version 450 core
// 2D plots: one instance per glyph, a quad on whole pixels mapped texel for texel onto the
// glyph's atlas bitmap (so text is exactly FreeType's raster). Rotated text swaps the axes.
layout(location = 0) in vec2 a_pos;    // screen px of the bitmap's top-left corner
layout(location = 1) in vec2 a_ex;     // screen px vector along the bitmap's rows (its width)
layout(location = 2) in vec2 a_ey;     // screen px vector down the bitmap's columns (its height)
layout(location = 3) in vec4 a_uv;     // atlas texels: x, y of the top-left, width, height

uniform vec2 u_viewport;

out vec2 v_texel;                      // atlas texel coordinates
flat out vec4 v_uv;

void main() {
  int id = gl_VertexID;
  vec2 f = vec2((id & 1) == 1 ? 1.0 : 0.0, (id & 2) == 2 ? 1.0 : 0.0);
  vec2 p = a_pos + a_ex * f.x + a_ey * f.y;
  v_texel = a_uv.xy + a_uv.zw * f;
  v_uv = a_uv;
  gl_Position = vec4(p.x / u_viewport.x * 2.0 - 1.0, 1.0 - p.y / u_viewport.y * 2.0, 0.0, 1.0);
}
