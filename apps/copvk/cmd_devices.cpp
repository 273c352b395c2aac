#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "copvk/engine/context.h"

namespace copvk::cli {

void add_devices_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("devices", "List Vulkan devices and which one copvk picks");
  auto request = std::make_shared<std::string>();
  cmd->add_option("--device", *request, "Device index or name substring (default: COPVK_DEVICE)");
  cmd->callback([request] {
    auto devices = enumerate_devices();
    std::string wanted = *request;
    if (wanted.empty())
      if (const char* env = std::getenv("COPVK_DEVICE")) wanted = env;
    std::size_t chosen = choose_device(devices, wanted);
    for (const auto& d : devices) {
      std::cout << (d.index == chosen ? "* " : "  ") << "[" << d.index << "] " << d.name << "\n"
                << "      type " << d.type << ", driver " << d.driver << ", Vulkan "
                << format_api_version(d.api_version) << ", subgroup " << d.subgroup_size
                << (d.usable ? "" : ", unusable: " + d.unusable_reason) << "\n";
    }
    std::cout << "chosen: [" << chosen << "] " << devices[chosen].name << "\n";
  });
}

}  // namespace copvk::cli
