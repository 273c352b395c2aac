#include "eval/frame_ious.h"

#include <algorithm>

#include "copvk/engine/silhouette_renderer.h"
#include "copvk/optim/pose_metrics.h"
#include "copvk/optim/roi_crop.h"
#include "io/image_io.h"

namespace copvk::eval {
namespace {

constexpr std::size_t kViewsPerBatch = 32;

struct CropTarget {
  std::size_t frame = 0;
  View view;
  std::vector<std::uint8_t> labels;
};

std::optional<CropTarget> crop_target(const hit::Bundle& bundle, std::size_t i,
                                      const results::FramePose& pose, int size) {
  const hit::Frame& fr = bundle.frames[i];
  const int w = fr.camera.width, h = fr.camera.height;
  const std::vector<std::uint8_t> object = io::mask_pixels(io::read_image(fr.object_mask));
  const auto crop = object_crop(object, w, h);
  if (!crop) return std::nullopt;
  std::vector<std::uint8_t> occluder;
  for (const auto& file : fr.occluder_masks) {
    const std::vector<std::uint8_t> m = io::mask_pixels(io::read_image(file));
    if (occluder.empty()) occluder.assign(m.size(), 0);
    for (std::size_t p = 0; p < m.size(); ++p) occluder[p] |= m[p];
  }
  CropTarget t;
  t.frame = i;
  t.labels = crop_labels(object, occluder, w, h, *crop, size);
  std::copy(pose.T_camera_from_object.begin(), pose.T_camera_from_object.end(),
            t.view.T_camera_from_object.begin());
  t.view.scale = float(pose.scale);
  t.view.K = crop_intrinsics({fr.camera.fx, fr.camera.fy, fr.camera.cx, fr.camera.cy}, *crop, size);
  return t;
}

}  // namespace

std::vector<std::optional<double>> frame_ious(const Context& context, const hit::Bundle& bundle,
                                              const EvalObject& object,
                                              const std::vector<const results::FramePose*>& poses,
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
    if (auto t = crop_target(bundle, i, *poses[i], render_size)) batch.push_back(std::move(*t));
    if (batch.size() == kViewsPerBatch) flush();
  }
  if (!batch.empty()) flush();
  return out;
}

}  // namespace copvk::eval
