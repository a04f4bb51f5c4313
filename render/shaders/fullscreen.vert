#version 460
// One triangle covering the screen, on the far plane (stored depth 1, or 0 with the reference
// mode's reversed Z): light passes test it with depth GREATER (LESS reversed) so sky pixels,
// cleared to the far plane, are never shaded.
layout(constant_id = 0) const bool kReferencePrecision = false;  // as common.glsl
layout(location = 0) out vec2 v_uv;

void main() {
  vec2 p = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
  v_uv = p;
  gl_Position = vec4(p * 2.0 - 1.0, kReferencePrecision ? 0.0 : 1.0, 1.0);
}
