// GpuScene::upload_lightmaps (gpu_scene.h): a level's lightmap pages in the chosen form and its
// parts' per-vertex UVs on the device.
#include <atomic>
#include <stdexcept>
#include <string>

#include "halogen/render/error.h"
#include "halogen/render/gpu_scene.h"

namespace halogen::render {

void GpuScene::upload_lightmaps(const Context& ctx, const LightmapSet& set, LightmapFormat format) {
  if (set.empty()) return;
  LightmapTexels texels;
  try {
    texels = encode_lightmaps(set, format);
  } catch (const std::invalid_argument& e) {
    throw Error(std::string("lightmaps: ") + e.what());
  }
  ImageDesc d;
  d.width = d.height = texels.size;
  d.layers = texels.pages;
  d.array_view = true;
  d.format = format == LightmapFormat::yuv_bc3 ? VK_FORMAT_BC3_UNORM_BLOCK : VK_FORMAT_R16G16B16A16_SFLOAT;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  GpuLightmaps out;
  out.format = format;
  out.pages = Image(ctx, d);
  upload_image(ctx, out.pages, texels.bytes);
  out.page_bytes = texels.bytes.size();
  std::vector<glm::vec4> uvs;
  for (const LightmapPart& part : set.parts) {
    if (part.vertex_uv.empty() || part.vertex_page.size() != part.vertex_uv.size()) {
      out.part_first.push_back(-1);
      continue;
    }
    out.part_first.push_back(static_cast<int32_t>(uvs.size()));
    for (std::size_t v = 0; v < part.vertex_uv.size(); ++v)
      uvs.emplace_back(part.vertex_uv[v], float(part.vertex_page[v]), 0.0f);
  }
  if (uvs.empty()) uvs.emplace_back(0.0f);  // a buffer of no size cannot be bound
  out.uvs = upload_buffer(ctx, std::as_bytes(std::span(uvs)), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  static std::atomic<uint64_t> uploads{0};
  out.id = ++uploads;
  lightmaps_ = std::move(out);
}

}  // namespace halogen::render
