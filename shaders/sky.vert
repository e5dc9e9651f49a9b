#version 450 core
// A full-screen triangle from gl_VertexID alone (no vertex buffer).
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
}
