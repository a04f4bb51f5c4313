// Included by every Halogen shader: the shared C++/GLSL definitions and set 0 (per view).
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/shared/shader_interface.h"

layout(set = 0, binding = 0, std140) uniform ViewBlock { ViewData u_view; };

// View-space position of the pixel at `uv` (0..1, top-left origin) with stored depth `stored`:
// the weapon view-model's projection in the first kWeaponDepthEnd of the range, the world's after.
vec3 view_position_from_depth(vec2 uv, float stored) {
  return is_weapon_depth(stored) ? view_position_from_depth(u_view.inv_weapon_proj, uv, weapon_depth_from_stored(stored))
                                 : view_position_from_depth(u_view.inv_proj, uv, world_depth_from_stored(stored));
}
