#version 450 core
// Screen-space glyph quads: positions in pixels from the top-left corner of the image.
layout(location = 0) in vec2 a_pixel;
layout(location = 1) in vec2 a_uv;

uniform vec2 u_viewport;   // width, height in pixels

out vec2 v_uv;

void main() {
  v_uv = a_uv;
  vec2 ndc = vec2(2.0 * a_pixel.x / u_viewport.x - 1.0, 1.0 - 2.0 * a_pixel.y / u_viewport.y);
  gl_Position = vec4(ndc, 0.0, 1.0);
}
