// The baker's spherical harmonics are the renderer's (render/sh.h: the one definition, which
// the image-based lighting at run time evaluates): named here in namespace bake, where the
// probe baker and its file format use them.
#pragma once

#include "halogen/render/sh.h"

namespace halogen::bake {

using render::kShCoefficients;
using render::Sh9;
using render::sh_add;
using render::sh_add_directional;
using render::sh_basis;
using render::sh_cosine_mean;

}  // namespace halogen::bake
