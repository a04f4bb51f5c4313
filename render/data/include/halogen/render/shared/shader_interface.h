// Structures shared by GLSL and C++ (uniform and storage buffer contents). Only vec4 and mat4
// members, so std140/std430 and C++ layouts agree without padding rules.
#ifndef HALOGEN_SHADER_INTERFACE_H
#define HALOGEN_SHADER_INTERFACE_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace halogen::shader {
using glm::mat4;
using glm::uvec4;
using glm::vec4;
#endif

// set 0, binding 0: per view.
struct ViewData {
  mat4 view;
  mat4 proj;
  mat4 inv_proj;
  mat4 inv_weapon_proj;  // the weapon view-model's projection, inverted (stored depth < kWeaponDepthEnd)
  vec4 viewport;  // width, height, 1/width, 1/height
  vec4 ambient;   // rgb: ambient light, a: unused
  // x: the local lights' shadow PCF kernel width in taps (1..4: 1, 4, 9, 16 taps); multisampled
  // (0 at one sample): y the stride of an edge sample's shadow taps (gbuffer_fetch.glsl); zw
  // unused
  vec4 options;
};

// set 0, binding 1: per draw, indexed by gl_InstanceIndex (the draw's firstInstance).
struct DrawData {
  mat4 world_view;            // object -> view space
  mat4 world_view_proj;       // object -> clip, this frame
  mat4 prev_world_view_proj;  // object -> clip, last frame (motion vectors)
  mat4 normal_matrix;         // inverse transpose of world_view (upper 3x3 used)
};

// set 1, binding 0: per material.
struct MaterialData {
  vec4 base_color;
  vec4 emissive;  // rgb, a: unused
  vec4 params;    // metallic, roughness, normal scale, occlusion strength
  vec4 flags;     // x: alpha cutoff (0: opaque), y: sun occlusion, z: 1 if normal-mapped, w: unused
};

// set 1, binding 3 (decal pass): one per decal of the frame, indexed by gl_InstanceIndex.
struct DecalData {
  mat4 box_to_clip;    // unit cube [-0.5, 0.5]^3 -> clip (the world's projection)
  mat4 view_to_box;    // view space -> the box's unit cube
  vec4 axis_x;         // view space, unit: the box's X axis (the decal image's u); w: array layer
  vec4 axis_z;         // view space, unit: the box's +Z, out of the surface; w: opacity (lifetime fade)
  vec4 fade;           // x: cos(fade start angle), y: cos(fade end angle), z: normal strength
                       // (0: the surface's normal is kept), w: unused
  vec4 specular;       // x: encoded spec power, y: spec intensity, z: 1 if the kind writes
                       // specular, w: unused
};

// Push constants of the directional (sun) light pass.
struct SunLightData {
  vec4 direction;  // view space, towards the light; w: unused
  vec4 color;      // rgb * intensity
};

// set 1, binding 7 (lighting): the sun's cascaded shadow maps. Cascade c is tile (c % 2, c / 2)
// of the 1024x1024 map at binding 6.
struct SunShadowData {
  mat4 view_to_cascade_clip[4];  // view space -> cascade clip (orthographic, depth 0..1)
  vec4 split_far;                // view depth where each cascade ends
  vec4 normal_offset;            // per cascade: normal offset in view units
  vec4 params;                   // x: cascade count (0: none), y: view depth where the shadow
                                 // starts to fade out, z: 1 / (fade length), w: 1 / kCascadeSize
};

// Push constants of the sky (the background drawn in the lighting pass).
struct SkyData {
  vec4 zenith;         // rgb, a: unused
  vec4 horizon;        // rgb
  vec4 ground;         // rgb
  vec4 sun_direction;  // world space, towards the sun; w: cos(disc radius), or 2 for no disc
  vec4 sun_color;      // rgb * intensity of the disc
};

// Push constants of a transparent part (transparent.frag): the first sun and its four lights.
struct TransparentData {
  vec4 sun_direction;  // view space, towards the light; w: 1 with a sun, 0 without
  vec4 sun_color;      // rgb * intensity
  uvec4 lights;        // indices into the set's lights, HALOGEN_NO_LIGHT past the last
};

// Push constants of the particle passes (particle*.frag, particle_depth.frag,
// particle_composite.frag).
struct ParticleData {
  vec4 params;  // x: the batch's softness in metres (0: a hard edge), y: the low-resolution
                // target's divisor (1, 2, 4), z: the upsample's relative depth tolerance, w: unused
};

// Push constants of the local light passes (volume marking, query and shading): 128 bytes,
// the minimum every device guarantees.
struct LocalLightData {
  mat4 volume_to_clip;       // unit volume mesh -> clip space
  vec4 position_radius;      // view-space position, radius
  vec4 color;                // rgb * intensity
  vec4 direction_cos_outer;  // view-space direction the spot shines along, cos(outer angle)
  vec4 params;               // x: cos(inner angle), y: 1 for spot lights, z: shadow index or -1,
                             // w: depth range shaded (0: the world's pixels, 1: the weapon's, 2: both)
};

// set 1, binding 5 (lighting): one per shadow-casting light of the frame.
struct ShadowData {
  mat4 view_to_light_clip[6];  // view space -> the light's clip space, per face
  vec4 params;                 // x: shadow strength (fade), y: shadow-map texel size (1/1024),
                               // z: normal offset in view units per unit of distance to the light,
                               // w: faces (1 spot, 6 point: 3x2 grid of kCubeTile-texel tiles)
};

// Push constants of the post pass (post.frag): PostProcess (post.h) for this frame.
struct PostData {
  vec4 tone;   // x: exposure, y: white (reinhard), z: bloom intensity / levels, w: grain intensity
  vec4 color;  // x: near depth, y: far depth (view metres), z: LUT size, w: unused
  uvec4 frame; // x: the frame index's low 32 bits (the grain's seed)
  vec4 motion; // unused (the motion blur has its own pass: MotionBlurData)
  vec4 dof;    // x: focus distance, y: focus range, z: transition (view metres), w: max radius (pixels)
  vec4 view;   // x: the far plane's view depth (the background's depth of field), y: halo intensity, z: halo radius
  vec4 lens;   // x: ghost intensity / bloom levels, y: ghosts, z: ghost spacing, w: width / height
};

// Push constants of the depth of field's passes (post_dof_prepare.frag, post_dof_gather.frag).
struct DofData {
  vec4 focus;   // as PostData::dof
  vec4 params;  // x: the far plane's view depth, yz: 1 / the half-size image's size, w: taps (gather)
};

// Push constants of the motion blur's gather (post_motion_blur.frag).
struct MotionBlurData {
  vec4 params;  // x: shutter, y: threshold (pixels: tiles whose neighbourhood moves less are copied), z: taps
  uvec4 frame;  // x: the frame index's low 32 bits (the taps' jitter)
};

// Push constants of a bloom pass (post_bloom_down.frag, post_bloom_up.frag) and of the motion
// blur's tile passes (post_motion_tiles.frag, post_motion_neighbors.frag).
struct BloomData {
  vec4 source;  // xy: 1 / the source image's size, zw: unused
  vec4 params;  // bloom: x exposure, y threshold, z knee (the first down-sample only); tiles: x shutter
};

#ifdef __cplusplus
}  // namespace halogen::shader
#endif
#endif
