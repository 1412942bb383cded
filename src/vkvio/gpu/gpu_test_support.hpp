// SPDX-License-Identifier: BSD-3-Clause
// Test-only helpers for Vulkan tests (included by *_test.cpp only): every GPU test runs with the
// validation layer and skips, with the reason, when the machine has no Vulkan device.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/context.hpp"
#include "vkvio/gpu/instance.hpp"

namespace vkvio::gpu::test {

/// Validation on (unless $VKVIO_TEST_NO_VALIDATION is set, for machines without the layer, where
/// the zero-message checks then pass trivially) and the device named by $VKVIO_TEST_DEVICE (index
/// or name substring), else the default choice.
inline ContextOptions test_context_options() {
  ContextOptions options;
  const char* no_validation = std::getenv("VKVIO_TEST_NO_VALIDATION");
  options.validation = no_validation == nullptr || *no_validation == '\0' || std::string(no_validation) == "0";
  if (const char* env = std::getenv("VKVIO_TEST_DEVICE"); env != nullptr) options.device = env;
  return options;
}

inline std::unique_ptr<Context> make_test_context() { return std::make_unique<Context>(test_context_options()); }

/// Why no Vulkan test can run here, or "" when a device exists. Creates the process's instance with
/// validation on (tests count validation messages), so call it before anything else touches Vulkan.
inline std::string why_no_vulkan_device() {
  try {
    Instance::get(test_context_options().validation);
    if (enumerate_devices().empty()) return "no Vulkan device (is VK_DRIVER_FILES set to lavapipe's ICD?)";
  } catch (const std::exception& e) {
    return std::string("Vulkan unavailable: ") + e.what();
  }
  return "";
}

/// Ends a recording whose last transfer wrote `device`: makes it visible to compute, copies
/// `bytes` of it into `readback`, submits, waits and invalidates `readback` for the host to read.
inline void finish_with_readback(CommandRecorder& recorder, const Buffer& device, Buffer& readback, uint64_t bytes) {
  recorder.transfer_to_compute_barrier();
  recorder.compute_to_transfer_barrier();
  recorder.copy(device, readback, bytes);
  recorder.to_host_barrier();
  recorder.end();
  recorder.submit_and_wait();
  readback.invalidate();
}

}  // namespace vkvio::gpu::test

/// Skips the current test when there is no Vulkan device.
#define VKVIO_REQUIRE_VULKAN()                                                 \
  do {                                                                         \
    const std::string vkvio_why_ = ::vkvio::gpu::test::why_no_vulkan_device(); \
    if (!vkvio_why_.empty()) GTEST_SKIP() << vkvio_why_;                       \
  } while (false)
