#pragma once
#include <CLI/CLI.hpp>

#include "hit/bundle.h"

namespace copvk::cli {

// The options of every command that reads HIT bundles.
void add_bundle_options(CLI::App& command, hit::LoadOptions& options);

}  // namespace copvk::cli
