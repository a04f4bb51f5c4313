#version 460
// Motion blur, step 1 (McGuire et al. 2012's TileMax): one fragment per kMotionTile^2 tile,
// the longest half-velocity (blur_half_velocity: RT2's motion over the shutter, halved, at
// most a tile) among the tile's pixels.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

#include "gbuffer_set.glsl"
layout(push_constant) uniform TileBlock { BloomData u_tiles; };
layout(location = 0) out vec4 out_color;

void main() {
  ivec2 first = ivec2(gl_FragCoord.xy) * kMotionTile;
  ivec2 size = ivec2(u_view.viewport.xy);
  vec2 best = vec2(0.0);
  float best_len = 0.0;
  for (int y = 0; y < kMotionTile; ++y) {
    for (int x = 0; x < kMotionTile; ++x) {
      ivec2 p = first + ivec2(x, y);
      if (p.x >= size.x || p.y >= size.y) continue;
      vec2 v = blur_half_velocity(decode_motion(texelFetch(u_motion_spec, p, 0).rg), u_view.viewport.xy, u_tiles.params.x);
      float len = dot(v, v);
      if (len > best_len) {
        best = v;
        best_len = len;
      }
    }
  }
  out_color = vec4(best, 0.0, 1.0);
}
