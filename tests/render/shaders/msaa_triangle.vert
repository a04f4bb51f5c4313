#version 460
// The MSAA plumbing test's triangle (msaa_test.cpp): the top-left half of the target, its long
// edge the diagonal from the bottom-left corner to the top-right one.
void main() {
  const vec2 corners[3] = vec2[](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0));
  gl_Position = vec4(corners[gl_VertexIndex], 0.0, 1.0);
}
