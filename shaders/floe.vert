#version 450 core
// One sphero-disk mesh (body frame, axis z), drawn once per floe: per-instance centre,
// orientation quaternion (w, x, y, z; body -> world) and the value the colour map shows.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 i_centre;
layout(location = 3) in vec4 i_quat;
layout(location = 4) in float i_value;

uniform mat4 u_view_proj;

out vec3 v_normal;
out vec3 v_world;
out float v_value;

vec3 rotate(vec4 q, vec3 v) {
  vec3 u = q.yzw;
  return v + 2.0 * cross(u, cross(u, v) + q.x * v);
}

void main() {
  vec3 world = i_centre + rotate(i_quat, a_position);
  v_world = world;
  v_normal = rotate(i_quat, a_normal);
  v_value = i_value;
  gl_Position = u_view_proj * vec4(world, 1.0);
}
