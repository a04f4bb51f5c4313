// VulkanTest: the GoogleTest fixture for every test that touches Vulkan. One Context per test
// binary, always with the validation layer on; each test fails if the layer reported any error
// while it ran. The first test prints which layer is active so the log shows it.
#pragma once

#include <memory>

#include <gtest/gtest.h>

#include "halogen/render/context.h"

namespace halogen::testing {

class VulkanTest : public ::testing::Test {
 protected:
  static render::Context& context();
  void SetUp() override;
  void TearDown() override;

 private:
  uint32_t errors_before_ = 0;
};

}  // namespace halogen::testing
