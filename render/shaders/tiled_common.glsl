// What the two tiled lighting steps share (tiled_cull.comp, tiled_lights.glsl): set 1 and the
// push constants.
#ifndef HALOGEN_TILED_COMMON_GLSL
#define HALOGEN_TILED_COMMON_GLSL
#include "local_light.glsl"

const int kTileSize = 16;  // pixels; the renderer's kTileSize

#include "gbuffer_set.glsl"
// Per tile (row-major), mask_words words: bit i set where light i may reach the tile.
layout(set = HALOGEN_SET_TILED, binding = HALOGEN_BINDING_TILE_MASKS, std430) buffer TileMaskBlock { uint u_tile_masks[]; };

layout(push_constant) uniform TiledBlock {
  uint light_count;
  uint tiles_x;
  uint tiles_y;
  uint mask_words;  // ceil(light_count / 32)
  uint first_word;  // this dispatch's window of lights: 32 * first_word onwards
  // Multisampled only: RendererSettings::msaa_lighting (0 edges, 1 talk, 2 every_sample) and
  // the edge thresholds (msaa_edge.glsl).
  uint scheme;
  float edge_depth, edge_normal, edge_material;
} u_tiled;

// The light evaluations (a light at a pixel, or at a sample) the shading made this frame.
layout(set = HALOGEN_SET_TILED, binding = HALOGEN_BINDING_TILED_COUNT, std430) buffer TiledCountBlock { uint u_pixel_lights; };

// The window: lights 32 * u_tiled.first_word onwards (bindings.h: why a uniform buffer).
layout(set = HALOGEN_SET_TILED, binding = HALOGEN_BINDING_TILED_LIGHTS, std140) uniform TiledLightBlock {
  LocalLightData u_window_lights[HALOGEN_LIGHT_WINDOW];
};
#endif
