#version 460
// One triangle covering the screen, on the far plane (depth 1): light passes test it with
// depth GREATER so sky pixels (cleared to 1) are never shaded.
layout(location = 0) out vec2 v_uv;

void main() {
  vec2 p = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
  v_uv = p;
  gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
}
