#pragma once
#include <CLI/CLI.hpp>

namespace copvk::cli {
// `copvk bench geometry`: E_SG, E_push, E_pull with gradients per evaluation, over T.
void add_bench_geometry_command(CLI::App& bench);
}  // namespace copvk::cli
