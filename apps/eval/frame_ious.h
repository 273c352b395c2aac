#pragma once
// The occlusion-aware IoU (docs/method.md, "Metrics") of predicted poses against a bundle's masks.
#include <optional>
#include <vector>

#include "copvk/engine/context.h"
#include "eval/eval_object.h"
#include "hit/bundle.h"
#include "results/poses_file.h"

namespace copvk::eval {

// Per frame of the bundle: the IoU of the pose `poses[i]` (null: none), its silhouette rendered
// on the GPU in the frame's R x R crop, against the object mask with occluder and outside-image
// pixels ignored. Nullopt where there is no pose or the object mask is empty.
std::vector<std::optional<double>> frame_ious(const Context& context, const hit::Bundle& bundle,
                                              const EvalObject& object,
                                              const std::vector<const cop::FramePose*>& poses,
                                              int render_size = 256);

}  // namespace copvk::eval
