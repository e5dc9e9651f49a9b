#version 450 core
// Floes coloured by a value (height, speed or layer: src/render/color_map.hpp) through
// viridis, lit by one directional light.
in vec3 v_normal;
in vec3 v_world;
in float v_value;

uniform vec2 u_range;        // value at the bottom and the top of the colour map
uniform vec3 u_light_dir;    // towards the light, unit
uniform vec3 u_eye;

out vec4 frag_color;

// viridis, a polynomial fit to matplotlib's table
vec3 viridis(float t) {
  const vec3 c0 = vec3(0.2777273272234177, 0.005407344544966578, 0.3340998053353061);
  const vec3 c1 = vec3(0.1050930431085774, 1.404613529898575, 1.384590162594685);
  const vec3 c2 = vec3(-0.3308618287255563, 0.214847559468213, 0.09509516302823659);
  const vec3 c3 = vec3(-4.634230498983486, -5.799100973351585, -19.33244095627987);
  const vec3 c4 = vec3(6.228269936347081, 14.17993336680509, 56.69055260068105);
  const vec3 c5 = vec3(4.776384997670288, -13.74514537774601, -65.35303263337234);
  const vec3 c6 = vec3(-5.435455855934631, 4.645852612178535, 26.3124352495832);
  return c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * (c5 + t * c6)))));
}

void main() {
  float t = clamp((v_value - u_range.x) / (u_range.y - u_range.x), 0.0, 1.0);
  vec3 base = viridis(t);
  vec3 n = normalize(v_normal);
  float diffuse = max(dot(n, u_light_dir), 0.0);
  vec3 h = normalize(u_light_dir + normalize(u_eye - v_world));
  float specular = pow(max(dot(n, h), 0.0), 32.0) * 0.25;
  frag_color = vec4(base * (0.35 + 0.65 * diffuse) + vec3(specular), 1.0);
}
