#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// Text and panels of the statistics overlay, given in pixels (origin top left).
layout(location = 0) in vec2 in_pixel;
layout(location = 1) in vec4 in_color;
layout(location = 0) out vec4 out_color;

void main() {
  out_color = in_color;
  gl_Position = vec4(in_pixel / frame.viewport.xy * 2.0 - 1.0, 0.0, 1.0);
}
