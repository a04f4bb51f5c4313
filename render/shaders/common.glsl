// Included by every Halogen shader: the shared C++/GLSL definitions and set 0 (per view).
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/shared/shader_interface.h"

layout(set = 0, binding = 0, std140) uniform ViewBlock { ViewData u_view; };

// View-space position of the pixel at `uv` (0..1, top-left origin) with stored depth `depth`.
vec3 view_position_from_depth(vec2 uv, float depth) { return view_position_from_depth(u_view.inv_proj, uv, depth); }
