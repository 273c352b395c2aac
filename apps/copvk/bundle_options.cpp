#include "bundle_options.h"

#include "interrupt.h"

namespace copvk::cli {

void add_bundle_options(CLI::App& command, hit::LoadOptions& options) {
  command.add_flag("--allow-outside-paths", options.allow_outside_paths,
                   "Follow paths in bundles that lead outside the bundle's folder (absolute "
                   "paths, '..', symlinks out); refused by default");
  options.poll = stop_if_interrupted;
}

}  // namespace copvk::cli
