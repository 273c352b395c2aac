#include "cop/tracked_start.h"

#include <vector>

#include "cop/eigen_pose.h"

namespace copvk::cop {

std::optional<SegmentStart> tracked_start(SegmentEnergies& energies, const Timeline& b,
                                          std::size_t from,
                                          const Eigen::Isometry3d& T_world_from_object,
                                          double scale, std::size_t to, const SegmentInput& to_in,
                                          int render_size, const MaskFitSettings& settings) {
  const Segment &fs = b.segments[from], &gs = b.segments[to];
  const bool forward = from < to;
  const std::size_t edge = forward ? fs.last_index : fs.first_index;
  const std::size_t grasp_edge = forward ? gs.first_index : gs.last_index;
  const auto& world_from_camera = b.frames[edge].T_world_from_camera;
  if (!world_from_camera || to_in.frames.empty() || edge == grasp_edge) return std::nullopt;
  const FramePoseGuess at_rest{edge, isometry(*world_from_camera).inverse() * T_world_from_object,
                               scale};
  std::vector<std::size_t> frames;
  for (std::size_t i = edge; i != grasp_edge;) {
    i = forward ? i + 1 : i - 1;
    frames.push_back(i);
  }
  const std::vector<MaskFit> fits =
      follow_masks(energies, b, at_rest, frames, render_size, settings);
  const FramePoseGuess& end = fits.back().pose;

  SegmentStart s;
  s.scale = scale;
  std::size_t fitted = 0;
  for (const MaskFit& f : fits) fitted += f.has_mask;
  s.preference = 1;  // agrees with the static neighbour (initialisations.h, propagated_start)
  s.source = "tracked from segment " + std::to_string(from) + " (static), " +
             std::to_string(fitted) + " frames by mask";
  const auto hand = camera_from_segment_frame(b, gs, grasp_edge);
  if (hand) {
    s.T_frame_from_object = hand->inverse() * end.T_camera_from_object;
    return s;
  }
  const std::size_t t = nearest_frame(to_in.frames, grasp_edge);
  s.T_frame_from_object =
      to_in.camera_from_frame[t].inverse() * carried(b, end, to_in.frames[t]).T_camera_from_object;
  return s;
}

}  // namespace copvk::cop
