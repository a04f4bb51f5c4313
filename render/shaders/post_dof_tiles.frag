#version 460
// Depth of field's near field, step 1 (post_pass.cpp): one fragment per kDofTile^2 tile of the
// half-size image, the largest near circle of confusion (full-size pixels, positive) among its
// pixels; 0 where the tile holds nothing in front of the in-focus band.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

layout(set = HALOGEN_SET_BLOOM, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_half;
layout(location = 0) out vec4 out_color;

void main() {
  ivec2 first = ivec2(gl_FragCoord.xy) * kDofTile;
  ivec2 size = textureSize(u_half, 0);
  float best = 0.0;
  for (int y = 0; y < kDofTile; ++y)
    for (int x = 0; x < kDofTile; ++x) {
      ivec2 p = first + ivec2(x, y);
      if (p.x < size.x && p.y < size.y) best = max(best, -texelFetch(u_half, p, 0).a);
    }
  out_color = vec4(best, 0.0, 0.0, 1.0);
}
