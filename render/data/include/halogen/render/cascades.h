// Cascaded shadow maps of the sun ("Sun - Real-Time Shadows" in the talk): split distances and
// the stabilised light matrices. Pure functions of the view and the sun; the extraction jobs
// call them and cull each cascade's casters, the backend only renders what they produced.
//
// Stabilisation, as the talk: each cascade's light matrix is built from the bounding sphere of
// the cascade's slice of the view frustum. The sphere's radius depends only on the projection
// and the split distances, so the cascade neither rotates nor resizes when the camera turns;
// its orientation is fixed by the sun direction alone. The projected world origin is then
// rounded to the nearest shadow-texel corner, so every world point lands on the same sub-texel
// position whichever way the camera moves: the map's content only shifts by whole texels.
// Halogen also rounds the depth offset to whole depth steps (the talk's PS3 maps were not D16
// depth textures; with D16 every sub-texel camera motion would otherwise shift stored depths).
#pragma once

#include <array>

#include <glm/glm.hpp>

#include "halogen/render/frame.h"

namespace halogen::render {

// The far view depth of each cascade (entries past settings.count are 0). The artist's splits
// when set (validated: increasing, positive); otherwise the practical split scheme between
// `znear` and min(shadow_distance, zfar).
std::array<float, kMaxCascades> cascade_splits(const CascadeSettings& settings, float znear, float zfar);

// Bounding sphere (view space: centre on the -Z axis at depth `centre_depth`) of the slice of a
// symmetric perspective frustum between view depths `n` and `f`.
struct SliceSphere {
  float centre_depth = 0.0f;
  float radius = 0.0f;
};
SliceSphere slice_bounding_sphere(const glm::mat4& proj, float n, float f);

// The cascades of `sun` for `view` (SunShadow::parts left empty). `origin` is the frame's
// (FrameDescription::origin): `view` is relative to it, and the texel snapping is done in the
// true world's light space, in double, so the grid stays fixed in the world when the origin
// follows the camera. Throws render::Error when the settings are absurd (count outside 1..4,
// splits not increasing).
SunShadow compute_sun_shadow(const View& view, const DirectionalLight& sun, uint32_t sun_index,
                             const glm::dvec3& origin);

// Whether a caster's bounding sphere can throw a shadow into a cascade: inside the cascade's
// box sideways and not beyond its far side. Casters between the sun and the box are kept: the
// shadow pass clamps their depth to the near plane, so they still cast.
bool cascade_caster_visible(const glm::mat4& cascade_view_proj, const glm::vec4& sphere);

}  // namespace halogen::render
