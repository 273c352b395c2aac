#include "eval/frame_ious.h"

#include <algorithm>

#include "copvk/engine/silhouette_renderer.h"
#include "copvk/optim/metrics/pose_metrics.h"
#include "hit/timeline.h"

namespace copvk::eval {
namespace {

constexpr std::size_t kViewsPerBatch = 32;

struct CropTarget {
  std::size_t frame = 0;
  View view;
  std::vector<std::uint8_t> labels;
};

}  // namespace

std::vector<std::optional<double>> frame_ious(const Context& context, const hit::Bundle& bundle,
                                              const EvalObject& object,
                                              const std::vector<const cop::FramePose*>& poses,
                                              int render_size) {
  const std::vector<float> vertices(object.vertices.begin(), object.vertices.end());
  RenderSettings settings;
  settings.width = settings.height = std::uint32_t(render_size);
  SilhouetteRenderer renderer(context, vertices, object.faces, settings);
  const std::size_t pixels = std::size_t(render_size) * render_size;

  std::vector<std::optional<double>> out(bundle.frames.size());
  std::vector<CropTarget> batch;
  const auto flush = [&] {
    std::vector<View> views;
    for (const CropTarget& t : batch) views.push_back(t.view);
    const std::vector<float> silhouettes = renderer.render(views);
    for (std::size_t b = 0; b < batch.size(); ++b)
      out[batch[b].frame] =
          occlusion_aware_iou(std::span(silhouettes).subspan(b * pixels, pixels), batch[b].labels);
    batch.clear();
  };
  for (std::size_t i = 0; i < bundle.frames.size(); ++i) {
    if (!poses[i] || !bundle.frames[i].object_visible) continue;
    if (auto crop = hit::frame_crop(bundle, i, render_size)) {
      View view;
      std::copy(poses[i]->T_camera_from_object.begin(), poses[i]->T_camera_from_object.end(),
                view.T_camera_from_object.begin());
      view.scale = float(poses[i]->scale);
      view.K = crop->intrinsics;
      batch.push_back({i, view, std::move(crop->labels)});
    }
    if (batch.size() == kViewsPerBatch) flush();
  }
  if (!batch.empty()) flush();
  return out;
}

}  // namespace copvk::eval
