// The smoke scene: FlightHelmet lit by one sun, the first thing Halogen renders end to end. The
// sandbox's headless scene mode, the first golden test and the benches use it, so they agree.
// Also where the bundled assets are: asset_path().
#pragma once

#include <string>

#include "halogen/render/frame.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/scene_description.h"

namespace halogen::render {

// Path of a bundled asset, `relative` to the project's assets/ folder (the HALOGEN_ASSET_DIR
// environment variable moves it).
std::string asset_path(const std::string& relative);

// The smoke frame for `asset` (every instance drawn, in the GpuScene numbering), at the given
// aspect ratio.
FrameDescription smoke_frame(const SceneAsset& asset, float aspect);

// The same setup as a scene description (camera framing the model, one sun), for the ECS path.
LoadedScene smoke_scene(SceneAsset asset, float aspect);

}  // namespace halogen::render
