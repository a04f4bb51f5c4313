// See vulkan_test.h.
#include "halogen/testing/vulkan_test.h"

#include <cstdio>

namespace halogen::testing {

render::Context& VulkanTest::context() {
  static std::unique_ptr<render::Context> ctx = [] {
    render::ContextDesc desc;
    desc.validation = true;
    auto c = std::make_unique<render::Context>(desc);
    std::printf("validation layer active: %s on '%s' (%s)\n", c->validation_layer_description().c_str(),
                c->info().name.c_str(), c->info().driver.c_str());
    return c;
  }();
  return *ctx;
}

void VulkanTest::SetUp() {
  render::Context& ctx = context();
  ASSERT_TRUE(ctx.validation_enabled()) << "tests must run with the validation layer";
  errors_before_ = ctx.validation_counts().error.load();
}

void VulkanTest::TearDown() {
  const uint32_t errors = context().validation_counts().error.load() - errors_before_;
  EXPECT_EQ(errors, 0u) << "the Vulkan validation layer reported " << errors << " error(s) during this test";
}

}  // namespace halogen::testing
