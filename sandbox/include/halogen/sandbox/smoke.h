// The smoke scene: FlightHelmet lit by one sun, the first thing Halogen renders end to end.
// The sandbox's headless run and the first golden test both use it, so they agree.
#pragma once

#include <string>

#include "halogen/render/frame.h"
#include "halogen/render/gpu_scene.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/scene_description.h"

namespace halogen::sandbox {

// Path of the bundled FlightHelmet (HALOGEN_ASSET_DIR overrides the assets folder).
std::string asset_path(const std::string& relative);

// The smoke frame for `asset` uploaded as `scene`, at the given aspect ratio.
render::FrameDescription smoke_frame(const render::SceneAsset& asset, const render::GpuScene& scene, float aspect);

// The same setup as a scene description (camera framing the model, one sun), for the ECS path.
render::LoadedScene smoke_scene(render::SceneAsset asset, float aspect);

}  // namespace halogen::sandbox
