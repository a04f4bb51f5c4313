// Transparents' lighting and order (extraction's jobs call these per TransparentPart; tests
// call them directly): the talk's forward pass lights each transparent object with four
// "uber-lights", so the four that matter most at the object are picked here, and the parts are
// drawn back to front.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "halogen/render/culling.h"
#include "halogen/render/frame.h"

namespace halogen::render {

// What `light` brings to the box `world` (world space, as the light): its intensity times the
// luminance of its colour times its distance attenuation at the box's nearest point (0 inside
// the radius' end and beyond), and for a spot its cone falloff towards the box's bounding
// sphere (full when the light is inside the sphere). 0 for a light that cannot reach the box.
float light_contribution(const LocalLight& light, const Bounds& world);

// The (up to) kTransparentLights lights of `lights` with the largest contribution at `world`,
// largest first; a tie goes to the lower index; lights that contribute nothing are left out
// (kNoLight fills the rest). The same input gives the same pick on any thread.
std::array<uint32_t, kTransparentLights> pick_transparent_lights(std::span<const LocalLight> lights,
                                                                 const Bounds& world);

// Back to front: the largest view depth first; equal depths keep their order (a stable sort,
// so the order of the display list decides and replays reproduce).
void sort_back_to_front(std::vector<TransparentPart>& parts);

// For frames built without extraction (scene files, the smoke scene, tests): moves the
// kDrawTransparent parts of frame.opaque into frame.transparent, each with its lights picked
// from frame.lights at its primitive's bounds in `asset` (the GpuScene numbering) and its view
// depth, sorted back to front. Call after the view and lights are set.
void move_transparents(FrameDescription& frame, const SceneAsset& asset);

}  // namespace halogen::render
