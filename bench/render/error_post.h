// error_bench's post-processing knobs (issue 23; docs/BENCHMARKS.md "Post-processing against
// references"): the motion blur against an average of many sub-frames in time, the depth of
// field against a brute-force scatter of the sharp frame by the model's own circles of
// confusion. error_bench.cpp calls run_post_knobs once per size.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "halogen/render/context.h"
#include "halogen/render/pipeline_cache.h"

namespace halogen::bench {

struct PostKnobOptions {
  int frames = 5;        // timed frames per setting (median)
  int subframes = 64;    // the motion blur reference's sub-frames across the shutter
  bool motion = true;    // the motion blur's rows
  bool dof = true;       // the depth of field's rows
  std::string image_dir;  // when set: each reference, default and off image as PNG there
};

// Renders the post scene at w x h, every setting of the two effects' knobs, and appends one JSON
// row per setting to `rows` (and a line per row to stdout).
void run_post_knobs(const render::Context& ctx, render::PipelineCache& cache, uint32_t w, uint32_t h,
                    const PostKnobOptions& opt, nlohmann::json& rows);

}  // namespace halogen::bench
