// JSON dumps of a FrameDescription and its FrameStats, for debugging and for the statistics
// files the sandbox and benchmarks write ("what ran, what was culled and skipped").
#pragma once

#include <string>

#include "halogen/render/frame.h"

namespace halogen::render {

std::string frame_to_json(const FrameDescription& frame);
std::string stats_to_json(const FrameStats& stats);

}  // namespace halogen::render
