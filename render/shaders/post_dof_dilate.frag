#version 460
// Depth of field's near field, step 2 (post_pass.cpp): per tile, the largest near CoC of the
// tiles within kDofTileReach whose circles can reach it (a tile dx, dy tiles away is at least
// kMotionTile * (max(|dx|, |dy|) - 1) full-size pixels away): the radius the near gather must
// search around any pixel of this tile.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

layout(set = HALOGEN_SET_BLOOM, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_tiles;
layout(location = 0) out vec4 out_color;

void main() {
  ivec2 t = ivec2(gl_FragCoord.xy);
  ivec2 last = textureSize(u_tiles, 0) - 1;
  float best = 0.0;
  for (int y = -kDofTileReach; y <= kDofTileReach; ++y)
    for (int x = -kDofTileReach; x <= kDofTileReach; ++x) {
      ivec2 q = t + ivec2(x, y);
      if (any(lessThan(q, ivec2(0))) || any(greaterThan(q, last))) continue;
      float v = texelFetch(u_tiles, q, 0).r;
      if (v > float(kMotionTile * (max(abs(x), abs(y)) - 1))) best = max(best, v);
    }
  out_color = vec4(best, 0.0, 0.0, 1.0);
}
