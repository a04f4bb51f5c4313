// See pipelines.h.
#include "halogen/render/pipelines.h"

#include <cstdlib>
#include <fstream>

#include "halogen/render/context.h"
#include "halogen/render/vk_check.h"

#ifndef HALOGEN_DEFAULT_SHADER_DIR
#error "render/CMakeLists.txt defines HALOGEN_DEFAULT_SHADER_DIR"
#endif

namespace halogen::render {

std::string shader_dir() {
  if (const char* d = std::getenv("HALOGEN_SHADER_DIR"); d && *d) return d;
  return HALOGEN_DEFAULT_SHADER_DIR;
}

OwnedShaderModule load_shader(const Context& ctx, const std::string& name) {
  const std::string path = shader_dir() + "/" + name + ".spv";
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error("shader '" + path + "' is missing (build the halogen_shaders target)");
  const std::streamsize size = in.tellg();
  if (size <= 0 || size % 4 != 0) throw Error("shader '" + path + "' is not SPIR-V (size " + std::to_string(size) + ")");
  std::vector<uint32_t> code(static_cast<std::size_t>(size) / 4);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(code.data()), size);
  if (code[0] != 0x07230203u) throw Error("shader '" + path + "' is not SPIR-V (bad magic)");

  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = static_cast<std::size_t>(size);
  info.pCode = code.data();
  VkShaderModule module;
  HALOGEN_VK(vkCreateShaderModule(ctx.device(), &info, nullptr, &module));
  return OwnedShaderModule(ctx.device(), module);
}

VkPipelineColorBlendAttachmentState opaque_blend() {
  VkPipelineColorBlendAttachmentState b{};
  b.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                     VK_COLOR_COMPONENT_A_BIT;
  return b;
}

VkPipelineColorBlendAttachmentState additive_blend() {
  VkPipelineColorBlendAttachmentState b = opaque_blend();
  b.blendEnable = VK_TRUE;
  b.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
  b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
  b.colorBlendOp = VK_BLEND_OP_ADD;
  b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
  b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
  b.alphaBlendOp = VK_BLEND_OP_ADD;
  return b;
}

VkCompareOp reversed_compare(VkCompareOp op) {
  switch (op) {
    case VK_COMPARE_OP_LESS: return VK_COMPARE_OP_GREATER;
    case VK_COMPARE_OP_LESS_OR_EQUAL: return VK_COMPARE_OP_GREATER_OR_EQUAL;
    case VK_COMPARE_OP_GREATER: return VK_COMPARE_OP_LESS;
    case VK_COMPARE_OP_GREATER_OR_EQUAL: return VK_COMPARE_OP_LESS_OR_EQUAL;
    default: return op;  // NEVER, EQUAL, NOT_EQUAL, ALWAYS mean the same
  }
}

OwnedPipeline create_compute_pipeline(const Context& ctx, VkPipelineCache cache, VkPipelineLayout layout,
                                      const std::string& shader, const std::vector<uint32_t>& specialization) {
  OwnedShaderModule module = load_shader(ctx, shader);
  std::vector<VkSpecializationMapEntry> entries;
  for (uint32_t i = 0; i < specialization.size(); ++i)
    entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
  const VkSpecializationInfo spec{static_cast<uint32_t>(entries.size()), entries.data(),
                                  specialization.size() * sizeof(uint32_t), specialization.data()};
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  if (!entries.empty()) info.stage.pSpecializationInfo = &spec;
  info.layout = layout;
  VkPipeline pipeline;
  HALOGEN_VK(vkCreateComputePipelines(ctx.device(), cache, 1, &info, nullptr, &pipeline));
  return OwnedPipeline(ctx.device(), pipeline);
}

namespace {
std::string pipeline_name(const GraphicsPipelineDesc& desc) {
  return desc.fragment_shader.empty() ? desc.vertex_shader : desc.vertex_shader + " + " + desc.fragment_shader;
}
}  // namespace

OwnedPipeline create_graphics_pipeline(const Context& ctx, VkPipelineCache cache, const GraphicsPipelineDesc& desc) {
  OwnedShaderModule vs = load_shader(ctx, desc.vertex_shader);
  OwnedShaderModule fs;
  if (!desc.fragment_shader.empty()) fs = load_shader(ctx, desc.fragment_shader);

  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vs;
  stages[0].pName = "main";
  stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fs;
  stages[1].pName = "main";
  std::vector<VkSpecializationMapEntry> entries;
  for (uint32_t i = 0; i < desc.specialization.size(); ++i)
    entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
  VkSpecializationInfo spec{static_cast<uint32_t>(entries.size()), entries.data(), desc.specialization.size() * sizeof(uint32_t),
                            desc.specialization.data()};
  if (!entries.empty()) stages[0].pSpecializationInfo = stages[1].pSpecializationInfo = &spec;

  VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vertex_input.vertexBindingDescriptionCount = static_cast<uint32_t>(desc.vertex_bindings.size());
  vertex_input.pVertexBindingDescriptions = desc.vertex_bindings.data();
  vertex_input.vertexAttributeDescriptionCount = static_cast<uint32_t>(desc.vertex_attributes.size());
  vertex_input.pVertexAttributeDescriptions = desc.vertex_attributes.data();

  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = desc.topology;

  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;

  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.depthClampEnable = desc.depth_clamp && ctx.info().depth_clamp;
  raster.depthBiasEnable = desc.depth_bias;
  raster.cullMode = desc.cull;
  raster.frontFace = desc.front_face;
  raster.lineWidth = 1.0f;

  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = desc.samples;
  if (!(ctx.info().sample_counts & desc.samples))
    throw Error("pipeline '" + pipeline_name(desc) + "': " + std::to_string(desc.samples) + " samples; device '" +
                ctx.info().name + "' renders " + sample_count_list(ctx.info().sample_counts));
  if (desc.sample_shading) {
    if (!ctx.info().sample_rate_shading)
      throw Error("pipeline '" + pipeline_name(desc) + "': per-sample shading; device '" + ctx.info().name +
                  "' lacks sampleRateShading");
    multisample.sampleShadingEnable = VK_TRUE;
    multisample.minSampleShading = 1.0f;
  }

  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = desc.depth_test;
  depth.depthWriteEnable = desc.depth_write;
  depth.depthCompareOp = desc.reversed_depth ? reversed_compare(desc.depth_compare) : desc.depth_compare;
  depth.stencilTestEnable = desc.stencil_test;
  depth.front = desc.stencil_front;
  depth.back = desc.stencil_back;

  std::vector<VkPipelineColorBlendAttachmentState> blend = desc.blend;
  if (blend.empty()) blend.assign(desc.color_formats.size(), opaque_blend());
  if (blend.size() != desc.color_formats.size())
    throw Error("pipeline '" + desc.vertex_shader + "/" + desc.fragment_shader +
                "': one blend state per colour attachment is required");
  VkPipelineColorBlendStateCreateInfo color_blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  color_blend.attachmentCount = static_cast<uint32_t>(blend.size());
  color_blend.pAttachments = blend.data();

  std::vector<VkDynamicState> dynamic_states = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                                                VK_DYNAMIC_STATE_STENCIL_REFERENCE};
  if (desc.depth_bias) dynamic_states.push_back(VK_DYNAMIC_STATE_DEPTH_BIAS);
  if (desc.blend_constants) dynamic_states.push_back(VK_DYNAMIC_STATE_BLEND_CONSTANTS);
  if (desc.dynamic_front_face) dynamic_states.push_back(VK_DYNAMIC_STATE_FRONT_FACE);
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = static_cast<uint32_t>(dynamic_states.size());
  dynamic.pDynamicStates = dynamic_states.data();

  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = static_cast<uint32_t>(desc.color_formats.size());
  rendering.pColorAttachmentFormats = desc.color_formats.data();
  rendering.depthAttachmentFormat = desc.depth_format;
  rendering.stencilAttachmentFormat = desc.stencil_format;

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.pNext = &rendering;
  info.stageCount = desc.fragment_shader.empty() ? 1 : 2;
  info.pStages = stages;
  info.pVertexInputState = &vertex_input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &color_blend;
  info.pDynamicState = &dynamic;
  info.layout = desc.layout;
  VkPipeline pipeline;
  HALOGEN_VK(vkCreateGraphicsPipelines(ctx.device(), cache, 1, &info, nullptr, &pipeline));
  return OwnedPipeline(ctx.device(), pipeline);
}

}  // namespace halogen::render
