#pragma once
// copvk's public API in one include: a Vulkan device (Context, or the host's own handles), the
// error type, and COP on a timeline in memory.
//
//   copvk::Context context;                  // lavapipe or a GPU; see ContextOptions
//   copvk::cop::Timeline timeline = ...;     // object, cameras, hands, segments, masks
//   copvk::cop::CopResult result = copvk::cop::run_cop(context, timeline, {});
//   auto poses = copvk::cop::complete_poses(timeline, copvk::cop::pose_samples(result));
//
// Every failure is a copvk::Error whose kind() says whether the input, the device or the
// numerics failed.
#include "copvk/cop/cop_run.h"
#include "copvk/cop/frame_poses.h"
#include "copvk/cop/grasp_prior_sets.h"
#include "copvk/cop/timeline.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
