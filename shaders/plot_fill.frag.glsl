#version 450 core
// A flat colour.
uniform vec4 u_color;      // sRGB rgb, alpha (straight)

out vec4 frag;

void main() { frag = u_color; }
