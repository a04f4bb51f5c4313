// Context: device choice, name override, and a validation messenger that really counts.
#include <gtest/gtest.h>

#include "halogen/render/context.h"
#include "halogen/render/gpu_resources.h"
#include "halogen/render/vk_check.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

TEST_F(VulkanTest, ContextReportsDeviceDriverAndApiVersion) {
  const DeviceInfo& info = context().info();
  EXPECT_FALSE(info.name.empty());
  EXPECT_FALSE(info.driver.empty());
  EXPECT_GE(info.api_version, VK_API_VERSION_1_3);
  EXPECT_TRUE(context().depth_stencil_format() == VK_FORMAT_D24_UNORM_S8_UINT ||
              context().depth_stencil_format() == VK_FORMAT_D32_SFLOAT_S8_UINT);
  std::printf("device: %s (%s), %s\n", info.name.c_str(), info.type.c_str(), info.driver.c_str());
}

TEST(Context, ValidationMessengerCountsErrors) {
  ContextDesc desc;
  desc.validation = true;
  Context ctx(desc);
  ASSERT_TRUE(ctx.validation_enabled());
  EXPECT_EQ(ctx.validation_counts().error.load(), 0u);
  // A zero-sized buffer violates VUID-VkBufferCreateInfo-size-00912: the layer must say so.
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = 0;
  info.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
  VkBuffer buffer = VK_NULL_HANDLE;
  (void)vkCreateBuffer(ctx.device(), &info, nullptr, &buffer);
  if (buffer) vkDestroyBuffer(ctx.device(), buffer, nullptr);
  EXPECT_GE(ctx.validation_counts().error.load(), 1u);
}

TEST(Context, DeviceOverrideByNameSelectsThatDevice) {
  ContextDesc any;
  const std::string name = Context(any).info().name;
  ContextDesc desc;
  desc.device_name = name.substr(0, 5);  // a case-insensitive substring is enough
  for (char& c : desc.device_name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  EXPECT_EQ(Context(desc).info().name, name);
}

TEST(Context, UnknownDeviceNameIsAClearError) {
  ContextDesc desc;
  desc.device_name = "no-such-gpu-9000";
  try {
    Context ctx(desc);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("no-such-gpu-9000"), std::string::npos) << msg;
    EXPECT_NE(msg.find("found:"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace halogen::render
