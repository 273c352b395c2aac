#include "copvk/cop/segment_input.h"

#include <cmath>

#include "cop/eigen_pose.h"
#include "cop/frame_crop.h"
#include "copvk/engine/error.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/geometry/row_major.h"

namespace copvk::cop {

HandContacts hand_contacts(const HandTrack& hand, const std::vector<std::size_t>& frames,
                           const std::vector<Eigen::Isometry3d>& camera_from_hand) {
  HandContacts out;
  out.frames = std::uint32_t(frames.size());
  out.fingertip_regions = hand.topology.fingertip_regions;
  std::vector<std::uint32_t> contacts;
  out.region_offsets.push_back(0);
  for (const auto& region : hand.topology.contact_regions) {
    contacts.insert(contacts.end(), region.begin(), region.end());
    out.region_offsets.push_back(std::uint32_t(contacts.size()));
  }
  std::vector<std::uint32_t> faces;
  for (const auto& f : hand.topology.faces) faces.insert(faces.end(), f.begin(), f.end());
  const std::size_t V = hand.vertex_count;
  for (std::size_t t = 0; t < frames.size(); ++t) {
    const Eigen::Isometry3d hand_from_camera = camera_from_hand[t].inverse();
    std::vector<float> in_hand(V * 3);
    for (std::size_t v = 0; v < V; ++v) {
      const float* p = &hand.vertices[(frames[t] * V + v) * 3];
      const Eigen::Vector3d q = hand_from_camera * Eigen::Vector3d(p[0], p[1], p[2]);
      for (int k = 0; k < 3; ++k) in_hand[3 * v + std::size_t(k)] = float(q[k]);
    }
    const std::vector<float> normals = angle_weighted_normals(in_hand, faces);
    for (std::uint32_t c : contacts)
      for (int k = 0; k < 3; ++k) {
        out.positions.push_back(in_hand[3 * c + std::size_t(k)]);
        out.normals.push_back(normals[3 * c + std::size_t(k)]);
      }
  }
  return out;
}

std::optional<Eigen::Isometry3d> camera_from_segment_frame(const Timeline& b, const Segment& s,
                                                           std::size_t i) {
  if (s.type == SegmentType::Static) {
    const auto& world = b.frames[i].T_world_from_camera;
    if (!world) return std::nullopt;
    return isometry(*world).inverse();
  }
  const auto it = s.hand ? b.hands.find(*s.hand) : b.hands.end();
  if (it == b.hands.end() || !it->second.T_camera_from_hand[i]) return std::nullopt;
  return isometry(*it->second.T_camera_from_hand[i]);
}

std::size_t nearest_frame(const std::vector<std::size_t>& frames, std::size_t i) {
  std::size_t best = 0;
  for (std::size_t t = 1; t < frames.size(); ++t)
    if (std::abs(double(frames[t]) - double(i)) < std::abs(double(frames[best]) - double(i)))
      best = t;
  return best;
}

Eigen::Isometry3d at_rest_in_frame(const Timeline& b, const Eigen::Isometry3d& camera_from_object,
                                   std::size_t f, std::size_t h) {
  const auto &wf = b.frames[f].T_world_from_camera, &wh = b.frames[h].T_world_from_camera;
  if (h == f || !wf || !wh) return camera_from_object;
  return isometry(*wh).inverse() * isometry(*wf) * camera_from_object;
}

std::vector<std::size_t> valid_frames(const Timeline& b, const Segment& s) {
  std::vector<std::size_t> out;
  for (std::size_t i = s.first_index; i <= s.last_index; ++i)
    if (b.frames[i].object_visible && camera_from_segment_frame(b, s, i)) out.push_back(i);
  return out;
}

std::vector<std::size_t> sample_frames(const std::vector<std::size_t>& valid, std::size_t count) {
  if (valid.size() <= count || count == 0) return valid;
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < count; ++j) {
    const double at = count == 1 ? 0 : double(j) * double(valid.size() - 1) / double(count - 1);
    const std::size_t pick = valid[std::size_t(std::lround(at))];
    if (out.empty() || out.back() != pick) out.push_back(pick);
  }
  return out;
}

SegmentInput segment_input(const Timeline& b, const Segment& s, std::size_t count,
                           int render_size) {
  SegmentInput in;
  const std::vector<std::size_t> valid = valid_frames(b, s);
  if (valid.empty())
    fail_input(
        "timeline " + b.name + ": segment " + segment_type_name(s.type) + " " +
        std::to_string(s.first) + "-" + std::to_string(s.last) +
        " has no frame with the object's mask" +
        (s.type == SegmentType::Static ? std::string(" and a camera pose") : " and its hand"));
  for (std::size_t i : sample_frames(valid, count)) {
    auto crop = frame_crop(b, i, render_size);
    if (!crop) continue;  // object_visible and the crop read the same mask
    in.frames.push_back(i);
    in.camera_from_frame.push_back(*camera_from_segment_frame(b, s, i));
    in.mask_centroids.push_back(crop->centroid);
    in.mask_pixels.push_back(crop->pixels);
    in.energies.T_camera_from_frame.push_back(row_major(in.camera_from_frame.back()));
    in.energies.crop_intrinsics.push_back(crop->intrinsics);
    in.energies.labels.insert(in.energies.labels.end(), crop->labels.begin(), crop->labels.end());
  }
  in.energies.frames = std::uint32_t(in.frames.size());
  if (s.type != SegmentType::Static)
    in.energies.hand = hand_contacts(b.hands.at(*s.hand), in.frames, in.camera_from_frame);
  return in;
}

}  // namespace copvk::cop
