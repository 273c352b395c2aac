#pragma once
// A loaded bundle as COP's in-memory input (cop/timeline.h): the object mesh read in metres,
// and the frames' masks read from the bundle's files when COP asks for them.
#include "cop/frame_crop.h"
#include "copvk/cop/timeline.h"
#include "hit/bundle.h"

namespace copvk::hit {

// Frame i's object mask and the union of its occluder masks, read from their files.
cop::FrameMasks read_frame_masks(const Bundle& bundle, std::size_t i);

// Frame i's crop from its mask files; nullopt where the object mask is empty.
std::optional<cop::FrameCrop> frame_crop(const Bundle& bundle, std::size_t i, int size);

// The bundle as a timeline. Its `masks` reads the files named at the time of the call, so the
// timeline does not refer to `bundle` afterwards. Throws copvk::Error (InvalidInput) where the
// object mesh cannot be read.
cop::Timeline timeline(const Bundle& bundle);

}  // namespace copvk::hit
