#include "copvk/optim/metrics/contact_metrics.h"

#include <algorithm>

namespace copvk {

ContactSet contact_set(const MeshDistance& object, std::span<const double> hand_vertices,
                       double threshold) {
  ContactSet out;
  for (std::size_t v = 0; v < hand_vertices.size() / 3; ++v)
    if (object.within({hand_vertices[3 * v], hand_vertices[3 * v + 1], hand_vertices[3 * v + 2]},
                      threshold))
      out.push_back(static_cast<std::uint32_t>(v));
  return out;
}

double contact_iou(const ContactSet& a, const ContactSet& b) {
  if (a.empty() || b.empty()) return 0;
  std::size_t common = 0;
  for (std::size_t i = 0, j = 0; i < a.size() && j < b.size();) {
    if (a[i] == b[j]) {
      ++common, ++i, ++j;
    } else if (a[i] < b[j]) {
      ++i;
    } else {
      ++j;
    }
  }
  return double(common) / double(a.size() + b.size() - common);
}

double stable_contact_agreement(std::span<const ContactSet> sets) {
  if (sets.empty()) return 0;
  double total = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    total += contact_iou(sets[i], sets[i]);
    for (std::size_t j = i + 1; j < sets.size(); ++j) total += 2 * contact_iou(sets[i], sets[j]);
  }
  return total / double(sets.size() * sets.size());
}

std::vector<FrameRange> stable_grasps(std::span<const ContactSet> sets, double tau) {
  std::vector<FrameRange> out;
  std::size_t t = 0;
  while (t < sets.size()) {
    if (sets[t].empty()) {
      ++t;
      continue;
    }
    std::size_t run_end = t;
    while (run_end + 1 < sets.size() && !sets[run_end + 1].empty()) ++run_end;
    FrameRange best{t, t};
    std::size_t l = t;
    for (std::size_t r = t + 1; r <= run_end; ++r) {
      for (std::size_t i = r; i-- > l;)
        if (!(contact_iou(sets[i], sets[r]) > tau)) {
          l = i + 1;
          break;
        }
      if (r - l > best.last - best.first) best = {l, r};
    }
    out.push_back(best);
    t = run_end + 1;
  }
  return out;
}

}  // namespace copvk
