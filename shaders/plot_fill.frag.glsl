#version 450 core
// A flat colour.
uniform vec4 u_color;      // linear rgb, alpha

out vec4 frag;

void main() { frag = u_color; }
