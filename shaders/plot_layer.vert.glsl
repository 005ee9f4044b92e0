#version 450 core
// 2D plots: a kept layer composited onto a framebuffer, one quad covering the viewport (the
// layer's rectangle).
void main() {
  int id = gl_VertexID;
  vec2 f = vec2((id & 1) == 1 ? 1.0 : 0.0, (id & 2) == 2 ? 1.0 : 0.0);
  gl_Position = vec4(2.0 * f - 1.0, 0.0, 1.0);
}
