#pragma once
// The targets that read a bundle's own files need a bundle around them: COPVK_FUZZ_BUNDLE
// names one (scripts/fuzz.sh makes it with `copvk synth`), copied once into the work folder.
#include <filesystem>

#include "hit/bundle.h"

namespace copvk::fuzz {

// The copy's folder; exits with a message when COPVK_FUZZ_BUNDLE is unset or not a bundle.
const std::filesystem::path& seed_bundle_folder();
// The copy, loaded.
const hit::Bundle& seed_bundle();

}  // namespace copvk::fuzz
