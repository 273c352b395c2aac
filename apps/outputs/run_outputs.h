#pragma once
// What `copvk run` writes from a COP result (docs/format.md, "Outputs of a run"): the poses,
// the segment reports, overlays and the glTF scene.
#include <filesystem>
#include <functional>
#include <vector>

#include "copvk/cop/cop_run.h"
#include "copvk/engine/context.h"
#include "hit/bundle.h"
#include "results/poses_file.h"
#include "results/run_files.h"

namespace copvk::outputs {

std::vector<results::SegmentReport> segment_reports(const hit::Bundle& bundle,
                                                    const cop::CopResult& result);

// overlays/FRAME.png for every posed frame: the image (or the object mask) with the object
// and the frame's hands drawn by the depth rasterizer, so each hides what it is in front of.
void write_overlays(const Context& context, const hit::Bundle& bundle,
                    const std::vector<cop::FramePose>& poses,
                    const std::filesystem::path& directory, const std::function<void()>& poll = {});

// scene.glb: the object moved by its world poses and the hands of the hand segments, at 30
// frames per second of source frame numbers.
void write_scene(const hit::Bundle& bundle, const std::vector<cop::FramePose>& poses,
                 const std::filesystem::path& file);

}  // namespace copvk::outputs
