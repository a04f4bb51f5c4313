// What the particle fragment shaders share: the push constants, the view depth of a pixel of the
// frame's depth; and, where HALOGEN_PARTICLE_QUADS is defined (particle.frag at full size,
// particle_low.frag into the low-resolution target), the atlas, the quads' varyings and one
// fragment's premultiplied light and coverage given the depth of the surface behind it.
#ifndef HALOGEN_PARTICLE_GLSL
#define HALOGEN_PARTICLE_GLSL
#include "common.glsl"

layout(push_constant) uniform ParticleBlock { ParticleData u_particles; };

// The view depth of the pixel `pixel` of the frame's depth (set 1): "infinitely" far where
// nothing was drawn.
float scene_view_depth(sampler2D depth, ivec2 pixel) {
  float stored = texelFetch(depth, pixel, 0).r;
  if (is_background_depth(stored)) return 1e30;
  return -view_position_from_depth((vec2(pixel) + 0.5) * u_view.viewport.zw, stored).z;
}

#ifdef HALOGEN_PARTICLE_QUADS
layout(set = HALOGEN_SET_PARTICLES, binding = HALOGEN_BINDING_PARTICLE_ATLAS) uniform sampler2D u_atlas;

layout(location = 0) in vec2 v_uv;
layout(location = 1) in vec4 v_color;
layout(location = 2) in float v_depth;

// Soft edges: the coverage fades to zero over the batch's softness as the particle nears the
// surface behind it (view depth `scene`), and is zero behind it.
vec4 particle_fragment(float scene) {
  vec4 t = texture(u_atlas, v_uv);
  float softness = u_particles.params.x;
  float gap = scene - v_depth;
  float fade = softness > 0.0 ? clamp(gap / softness, 0.0, 1.0) : (gap >= 0.0 ? 1.0 : 0.0);
  float c = t.a * fade;
  return vec4(v_color.rgb * t.rgb * c, v_color.a * c);
}

#endif  // HALOGEN_PARTICLE_QUADS
#endif
