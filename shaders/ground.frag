#version 450

// Ground colour (per vertex, see ground.vert) times faint grid lines. The lines darken the
// linear colour to 85 %; in the gamma-2.2 encoding that is a factor 0.85^(1/2.2) = 0.929
// (a product commutes with the encoding), weighted by how much of the ground is not faded.
layout(location = 0) in vec2 in_grid;
layout(location = 1) in vec3 in_color;
layout(location = 2) in float in_lines;
layout(location = 0) out vec4 out_color;

void main() {
  const vec2 line = abs(fract(in_grid + 0.5) - 0.5);
  const float on_line = 1.0 - smoothstep(0.0, 0.02, min(line.x, line.y));
  out_color = vec4(in_color * (1.0 - 0.0712 * on_line * in_lines), 1.0);
}
