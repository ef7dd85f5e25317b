// SPDX-License-Identifier: BSD-3-Clause
// `octoray devices`: the Vulkan devices, whether the vulkan backend can use each, and
// what `--backend auto` picks here.
#include "cli_checks.hpp"
#include "commands.hpp"

#include <octoray/backend.hpp>

#include <iostream>

namespace octoray::cli {

void add_devices_command(CLI::App& app, int& exit_code) {
  CLI::App* command = app.add_subcommand("devices", "List Vulkan devices and whether the vulkan backend can use them");
  command->callback([&exit_code] {
    const auto devices = list_compute_devices();
    for (const ComputeDevice& device : devices) {
      std::cout << device.index << ": " << device.name << " (" << device.type << ", Vulkan " << device.api_version
                << ") " << (device.usable ? "usable" : "not usable: " + device.reason) << '\n';
    }
    const std::string why_not = backend_unavailable_reason(Backend::vulkan);
    if (devices.empty() || !why_not.empty()) std::cout << "vulkan backend unavailable: " << why_not << '\n';
    std::cout << explain_backend(Backend::automatic) << '\n';
    exit_code = kExitOk;
  });
}

void add_device_option(CLI::App& command, int& device_index) {
  command.add_option("--device", device_index, "Vulkan device for --backend vulkan/auto (see `octoray devices`)")
      ->check(at_least(0));
}

}  // namespace octoray::cli
