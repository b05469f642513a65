#version 450

// Multiplier for the ground colour under the contact shadow (see shadow.vert).
layout(location = 0) in vec3 in_factor;
layout(location = 0) out vec4 out_color;

void main() { out_color = vec4(in_factor, 1.0); }
