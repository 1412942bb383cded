// SPDX-License-Identifier: BSD-3-Clause
// `vkvio devices`: every Vulkan device with what the Vulkan frontend depends on.
#include <fmt/core.h>

#include "commands.hpp"
#include "vkvio/core/error.hpp"

#if VKVIO_WITH_VULKAN
#include "vkvio/gpu/device_info.hpp"
#endif

namespace vkvio::app {

void register_devices_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("devices", "List Vulkan devices: type, versions, subgroups, shared memory, queues");
  cmd->callback([] {
#if VKVIO_WITH_VULKAN
    const auto devices = gpu::enumerate_devices();
    if (devices.empty()) {
      throw Error("no Vulkan device found; check the driver (VK_DRIVER_FILES / VK_ICD_FILENAMES)");
    }
    for (const auto& d : devices) {
      fmt::print("[{}] {}\n", d.index, d.name);
      fmt::print("    type                 {}\n", d.type_name());
      fmt::print("    vendor/device id     0x{:04x} / 0x{:04x}\n", d.vendor_id, d.device_id);
      fmt::print("    Vulkan API           {}\n", d.api_version_string());
      fmt::print("    driver               {} {} ({})\n", d.driver_name, d.driver_version_string(), d.driver_info);
      fmt::print("    subgroup size        {} (min {}, max {})\n", d.subgroup_size, d.min_subgroup_size,
                 d.max_subgroup_size);
      fmt::print("    subgroup operations  {}\n", gpu::subgroup_operations_string(d.subgroup_operations));
      fmt::print("    subgroup stages      {}\n", gpu::shader_stages_string(d.subgroup_stages));
      fmt::print("    shared memory        {} bytes\n", d.shared_memory_bytes);
      fmt::print("    max workgroup        {} invocations ({} x {} x {})\n", d.max_workgroup_invocations,
                 d.max_workgroup_size[0], d.max_workgroup_size[1], d.max_workgroup_size[2]);
      fmt::print("    16-bit storage       {}\n", d.storage_buffer_16bit ? "yes" : "no");
      fmt::print("    device-local memory  {:.1f} GiB\n", static_cast<double>(d.device_local_bytes) / (1u << 30));
      fmt::print("    timestamps           {} (period {} ns, compute+graphics {})\n",
                 d.timestamps_supported() ? "yes" : "no", d.timestamp_period_ns,
                 d.timestamp_compute_and_graphics ? "yes" : "no");
      fmt::print("    Vulkan frontend      tracking variant '{}', queue family {}{}\n",
                 d.has_subgroup_arithmetic() ? "subgroup" : "shared", d.compute_queue_family,
                 d.compute_only_family ? " (compute-only)" : "");
      for (const auto& q : d.queue_families) {
        fmt::print("    queue family {}       {} x{} (timestamp bits {})\n", q.index, gpu::queue_flags_string(q.flags),
                   q.queue_count, q.timestamp_valid_bits);
      }
    }
#else
    throw Error("this build has no Vulkan support (configured with VKVIO_WITH_VULKAN=OFF)");
#endif
  });
}

}  // namespace vkvio::app
