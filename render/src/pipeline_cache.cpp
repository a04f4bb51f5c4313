// See pipeline_cache.h.
#include "halogen/render/pipeline_cache.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "halogen/render/context.h"
#include "halogen/render/log.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

std::string uuid_hex(const DeviceInfo& info) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (uint8_t b : info.pipeline_cache_uuid) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

// True when `data` starts with a VkPipelineCacheHeaderVersionOne written for this device.
bool header_matches(const std::vector<char>& data, const DeviceInfo& info) {
  VkPipelineCacheHeaderVersionOne header;
  if (data.size() < sizeof header) return false;
  std::memcpy(&header, data.data(), sizeof header);
  return header.headerVersion == VK_PIPELINE_CACHE_HEADER_VERSION_ONE && header.vendorID == info.vendor_id &&
         header.deviceID == info.device_id &&
         std::memcmp(header.pipelineCacheUUID, info.pipeline_cache_uuid.data(), VK_UUID_SIZE) == 0;
}

}  // namespace

std::string PipelineCache::default_folder() {
  if (const char* d = std::getenv("HALOGEN_CACHE_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/halogen";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/halogen";
  return ".halogen-cache";
}

PipelineCache::PipelineCache(const Context& ctx, std::string folder) : ctx_(ctx) {
  std::vector<char> data;
  if (!folder.empty()) {
    path_ = folder + "/pipelines-" + uuid_hex(ctx.info()) + ".bin";
    std::ifstream in(path_, std::ios::binary);
    if (in) {
      data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      if (!header_matches(data, ctx.info())) {
        HALOGEN_LOG_WARN("pipeline cache '%s' was written by another device or driver; starting empty",
                         path_.c_str());
        data.clear();
      }
    }
  }
  VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  info.initialDataSize = data.size();
  info.pInitialData = data.empty() ? nullptr : data.data();
  VkPipelineCache raw;
  HALOGEN_VK(vkCreatePipelineCache(ctx.device(), &info, nullptr, &raw));
  cache_ = OwnedPipelineCache(ctx.device(), raw);
  loaded_bytes_ = data.size();
}

PipelineCache::~PipelineCache() { save(); }

void PipelineCache::save() const {
  if (path_.empty()) return;
  std::size_t size = 0;
  if (vkGetPipelineCacheData(ctx_.device(), cache_, &size, nullptr) != VK_SUCCESS) return;
  std::vector<char> data(size);
  if (vkGetPipelineCacheData(ctx_.device(), cache_, &size, data.data()) != VK_SUCCESS) return;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path_).parent_path(), ec);
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out || !out.write(data.data(), static_cast<std::streamsize>(size))) {
      HALOGEN_LOG_WARN("pipeline cache '%s' could not be written", tmp.c_str());
      return;
    }
  }
  std::filesystem::rename(tmp, path_, ec);
  if (ec) HALOGEN_LOG_WARN("pipeline cache '%s' could not be saved: %s", path_.c_str(), ec.message().c_str());
}

}  // namespace halogen::render
