#version 460
// Motion blur, step 2 (McGuire et al. 2012's NeighborMax): per tile, the longest of the 3x3
// tiles' maxima around it: a pixel's blur can reach one tile, so this is every motion that
// may smear into the tile.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = HALOGEN_SET_BLOOM, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_tiles;
layout(location = 0) out vec4 out_color;

void main() {
  ivec2 t = ivec2(gl_FragCoord.xy);
  ivec2 last = textureSize(u_tiles, 0) - 1;
  vec2 best = vec2(0.0);
  float best_len = 0.0;
  for (int y = -1; y <= 1; ++y) {
    for (int x = -1; x <= 1; ++x) {
      vec2 v = texelFetch(u_tiles, clamp(t + ivec2(x, y), ivec2(0), last), 0).rg;
      float len = dot(v, v);
      if (len > best_len) {
        best = v;
        best_len = len;
      }
    }
  }
  out_color = vec4(best, 0.0, 1.0);
}
