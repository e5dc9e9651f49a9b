#version 450 core
// The sky: a vertical gradient from the horizon colour (bottom row) to the zenith (top row).
uniform vec3 u_horizon;
uniform vec3 u_zenith;
uniform float u_height;  // framebuffer height, pixels

out vec4 frag_color;

void main() {
  float t = gl_FragCoord.y / u_height;
  frag_color = vec4(mix(u_horizon, u_zenith, t), 1.0);
}
