// Shader modules and graphics pipelines. SPIR-V is compiled from render/shaders/ at build time
// (cmake/HalogenShaders.cmake) into the build's shaders/ folder; HALOGEN_SHADER_DIR overrides
// where it is read from. Pipelines use dynamic rendering (no VkRenderPass objects) with viewport,
// scissor and stencil reference (and depth bias, blend constants where enabled) dynamic;
// everything else is baked from GraphicsPipelineDesc.
#pragma once

#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "halogen/render/vk_owned.h"

namespace halogen::render {

class Context;

std::string shader_dir();

// Loads `<shader_dir>/<name>.spv`; throws render::Error naming the file if it is missing.
OwnedShaderModule load_shader(const Context& ctx, const std::string& name);

struct GraphicsPipelineDesc {
  VkPipelineLayout layout = VK_NULL_HANDLE;
  std::string vertex_shader;    // e.g. "gbuffer.vert"
  std::string fragment_shader;  // empty: depth/stencil-only pipeline
  std::vector<VkVertexInputBindingDescription> vertex_bindings;
  std::vector<VkVertexInputAttributeDescription> vertex_attributes;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;

  std::vector<VkFormat> color_formats;
  // One per colour attachment; empty means opaque writes of all channels everywhere.
  std::vector<VkPipelineColorBlendAttachmentState> blend;
  VkFormat depth_format = VK_FORMAT_UNDEFINED;
  VkFormat stencil_format = VK_FORMAT_UNDEFINED;
  // One of DeviceInfo::sample_counts (checked). `sample_shading`: every covered sample runs the
  // fragment shader, its inputs at the sample's position (minSampleShading 1); needs
  // DeviceInfo::sample_rate_shading (checked). A shader that reads gl_SampleID shades per sample
  // whatever this says (the Vulkan rule).
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  bool sample_shading = false;

  VkCullModeFlags cull = VK_CULL_MODE_BACK_BIT;
  VkFrontFace front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  bool depth_clamp = false;  // light volumes: never clipped by the far plane
  bool depth_bias = false;  // shadow maps: depth bias on, set per draw with vkCmdSetDepthBias
  bool blend_constants = false;  // blend constants dynamic (vkCmdSetBlendConstants per draw)
  // The winding is dynamic (vkCmdSetFrontFace per draw, Vulkan 1.3 core): mirrored transforms
  // (a negative determinant) turn a mesh's counter-clockwise front faces clockwise.
  bool dynamic_front_face = false;
  bool depth_test = false;
  bool depth_write = false;
  VkCompareOp depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
  bool stencil_test = false;
  VkStencilOpState stencil_front{};
  VkStencilOpState stencil_back{};
  // Reversed Z (the reference mode's depth buffer): the depth test's sense flips, LESS <->
  // GREATER and LESS_OR_EQUAL <-> GREATER_OR_EQUAL, so descriptions are written once for the
  // standard convention.
  bool reversed_depth = false;
  // Specialization constants of both stages: constant_id i takes specialization[i].
  std::vector<uint32_t> specialization;
};

// The compare op that means the same with reversed Z.
VkCompareOp reversed_compare(VkCompareOp op);

OwnedPipeline create_graphics_pipeline(const Context& ctx, VkPipelineCache cache, const GraphicsPipelineDesc& desc);

// A compute pipeline from `<shader>.spv` (e.g. "tiled_lights.comp"), constant_id i taking
// specialization[i].
OwnedPipeline create_compute_pipeline(const Context& ctx, VkPipelineCache cache, VkPipelineLayout layout,
                                      const std::string& shader, const std::vector<uint32_t>& specialization = {});

// Additive blending (ONE, ONE) on colour and alpha: light accumulation.
VkPipelineColorBlendAttachmentState additive_blend();
VkPipelineColorBlendAttachmentState opaque_blend();

}  // namespace halogen::render
