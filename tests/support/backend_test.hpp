// SPDX-License-Identifier: BSD-3-Clause
// A test run once per backend of the backend table: skipped where the backend cannot run
// here, and the Vulkan one under the validation layer. Instantiate with
// INSTANTIATE_TEST_SUITE_P(Backends, Suite, ::testing::ValuesIn(all_backends()), test::backend_name).
#pragma once

#include "support/vulkan_validation.hpp"

#include <octoray/backend.hpp>

#include <gtest/gtest.h>

#include <string>

namespace octoray::test {

class BackendTest : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (!backend_available(GetParam())) GTEST_SKIP() << backend_unavailable_reason(GetParam());
    if (GetParam() == Backend::vulkan) validation_.start();
  }
  void TearDown() override { validation_.expect_no_messages(); }

 private:
  VulkanValidation validation_;
};

inline std::string backend_name(const ::testing::TestParamInfo<Backend>& info) {
  return std::string(to_string(info.param));
}

}  // namespace octoray::test
