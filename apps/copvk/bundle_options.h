#pragma once
#include <CLI/CLI.hpp>

#include "hit/bundle.h"

namespace copvk::cli {

// The options of every command that reads HIT bundles; loading stops at Ctrl-C or SIGTERM.
void add_bundle_options(CLI::App& command, hit::LoadOptions& options);

}  // namespace copvk::cli
