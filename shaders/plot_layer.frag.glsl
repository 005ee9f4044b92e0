#version 450 core
// The layer's texel under this pixel (premultiplied colour, alpha), for source-over blending
// with GL_ONE, GL_ONE_MINUS_SRC_ALPHA.
uniform sampler2D u_layer;
uniform vec2 u_origin;   // window coordinates of the layer's bottom-left corner

out vec4 frag;

void main() { frag = texelFetch(u_layer, ivec2(gl_FragCoord.xy - u_origin), 0); }
