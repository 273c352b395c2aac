#pragma once
// `copvk grasps`: a bundle's ground-truth contact sets per hand, and the timeline the paper's
// stable-grasp extraction (eq. 1) makes of them.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "copvk/optim/metrics/contact_metrics.h"
#include "hit/bundle.h"

namespace copvk::hit {

// Per side, per frame: the bundle's ground-truth contact sets where it has them, else computed
// from its ground-truth hand vertices, object poses and cameras (ground_truth.T_world_from_camera,
// else the frames') against the ground-truth object mesh (else object.mesh). A frame without an
// object pose has no contact. Throws copvk::Error (InvalidInput) naming what is missing.
std::map<std::string, std::vector<ContactSet>> ground_truth_contacts(const Bundle& bundle);

// Stable grasps (eq. 1, per hand, `tau`); where the two hands' grasps overlap the longer one
// stays. Frames between them are unstable (the hand in contact, or the neighbouring grasp's)
// where a hand touches the object and static where none does; consecutive segments share their
// boundary frame, as the format asks.
std::vector<Segment> grasp_timeline(const Bundle& bundle,
                                    const std::map<std::string, std::vector<ContactSet>>& contacts,
                                    double tau);

// The segments as hit.json's "segments" array.
nlohmann::json segments_json(const std::vector<Segment>& segments);

}  // namespace copvk::hit
