#version 450 core
// One colour (alpha < 1 for the water), lit by the directional light.
in vec3 v_normal;
in vec3 v_world;

uniform vec4 u_color;
uniform vec3 u_light_dir;
uniform vec3 u_eye;
uniform float u_shininess;

out vec4 frag_color;

void main() {
  vec3 n = normalize(v_normal);
  if (dot(n, u_eye - v_world) < 0.0) n = -n;  // two-sided: light the side that is seen
  float diffuse = max(dot(n, u_light_dir), 0.0);
  vec3 h = normalize(u_light_dir + normalize(u_eye - v_world));
  float specular = u_shininess > 0.0 ? pow(max(dot(n, h), 0.0), u_shininess) * 0.4 : 0.0;
  frag_color = vec4(u_color.rgb * (0.45 + 0.55 * diffuse) + vec3(specular), u_color.a);
}
