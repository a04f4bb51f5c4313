// PipelineCache: persisted per device, and a foreign or corrupt file is ignored, not trusted.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

std::string fresh_dir(const char* name) {
  const auto dir = std::filesystem::path(testing::test_output_dir()) / name;
  std::filesystem::remove_all(dir);
  return dir.string();
}

TEST_F(VulkanTest, PipelineCacheIsWrittenAndReadBack) {
  const std::string dir = fresh_dir("pipeline-cache");
  std::string path;
  {
    PipelineCache cache(context(), dir);
    EXPECT_EQ(cache.loaded_bytes(), 0u);
    DeferredRenderer renderer(context(), cache, {32, 32});  // builds every pipeline
    path = cache.path();
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  const auto size = std::filesystem::file_size(path);
  EXPECT_GE(size, sizeof(VkPipelineCacheHeaderVersionOne));
  PipelineCache again(context(), dir);
  EXPECT_EQ(again.loaded_bytes(), size);
}

TEST_F(VulkanTest, PipelineCacheFromAnotherDeviceIsIgnored) {
  const std::string dir = fresh_dir("pipeline-cache-foreign");
  std::string path;
  { path = PipelineCache(context(), dir).path(); }
  std::vector<char> bytes(64, 0);
  bytes[4] = 1;  // header version 1, but vendor/device/UUID all zero
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size()));
  PipelineCache cache(context(), dir);
  EXPECT_EQ(cache.loaded_bytes(), 0u);
}

}  // namespace
}  // namespace halogen::render
