// Per-frame uniforms shared by every graphics shader. Layout mirrors FrameUniforms in
// runtime/frame_uniforms.h (std140); change both together.
const int kShadowGrid = 32;

layout(set = 0, binding = 0, std140) uniform Frame {
  mat4 view_proj;
  vec4 camera_pos;    // xyz world camera position
  vec4 light_dir;     // xyz unit direction the light travels (towards the scene)
  vec4 base_color;    // rgb albedo; a = 1 when the base-colour texture is used
  vec4 material;      // ambient, diffuse, specular, shininess
  vec4 ground;        // plane height y, half extent, centre x, centre z
  vec4 shadow_grid;   // grid origin x, origin z, cell size, strength (0 = no contact shadow)
  vec4 viewport;      // width px, height px, marker diameter px, 1 = ground drawn
  vec4 ground_color;  // rgb
  vec4 background;    // rgb clear colour (the ground fades into it)
  vec4 occlusion[kShadowGrid * kShadowGrid / 4];  // blurred occlusion per cell, 4 per vec4
} frame;

// Linear colour to the display's gamma-2.2 encoding (targets are UNORM, not sRGB).
vec3 encode_gamma(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }
