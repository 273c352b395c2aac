#include "hit/grasp_priors_file.h"

#include <cmath>
#include <set>
#include <utility>

#include "cop/eigen_pose.h"
#include "hit/json_fields.h"
#include "hit/problems.h"
#include "io/atomic_file.h"

namespace copvk::hit {
namespace {

using cop::GraspPriors;
using cop::GraspPriorSet;
using cop::PriorFrame;

using nlohmann::json;
namespace fs = std::filesystem;

Matrix4 matrix4(const ObjectInHand& pose) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = pose.rotation;
  m.translation() = pose.translation;
  return cop::matrix4(m);
}

ObjectInHand object_in_hand(const Matrix4& m) {
  const Eigen::Isometry3d t = cop::isometry(m);
  return {t.linear(), t.translation()};
}

class PriorsReader {
 public:
  explicit PriorsReader(const fs::path& file) : f_(problems_, file) {}

  GraspPriors read(const json& doc, const std::string& title) {
    if (!doc.is_object()) {
      f_.problem("", "expected a JSON object, got " + describe(doc));
      problems_.throw_if_any(title);
    }
    if (const auto v = f_.number(doc, "copvk_priors", ""); v && std::floor(*v) != 1)
      f_.problem("copvk_priors", "format version " + doc["copvk_priors"].dump() +
                                     " is not supported; this " + "copvk reads version 1 (1.x)");
    problems_.throw_if_any(title);
    f_.unknown_members(doc, "", {"copvk_priors", "frame", "hand_frame", "priors"}, out_.warnings);
    if (const auto s = f_.string(doc, "hand_frame", "")) out_.hand_frame = *s;
    out_.frame = PriorFrame::Hand;
    if (doc.contains("frame"))
      if (const auto s = f_.string(doc, "frame", "")) {
        if (*s == "palm")
          out_.frame = PriorFrame::Palm;
        else if (*s != "hand")
          f_.problem("frame", "expected \"palm\" or \"hand\", got " + describe(doc["frame"]));
      }
    const json* sets = f_.member(doc, "priors", "", true);
    if (sets && !sets->is_array())
      f_.problem("priors",
                 "expected an array of priors per category and hand, got " + describe(*sets));
    else if (sets)
      for (std::size_t i = 0; i < sets->size(); ++i) read_set((*sets)[i], index_path("priors", i));
    problems_.throw_if_any(title);
    return std::move(out_);
  }

 private:
  void read_set(const json& rec, const std::string& at) {
    if (!rec.is_object()) {
      f_.problem(at, "expected an object {category, hand, samples, poses}, got " + describe(rec));
      return;
    }
    f_.unknown_members(rec, at, {"category", "hand", "samples", "poses"}, out_.warnings);
    GraspPriorSet set;
    bool ok = true;
    if (const auto category = f_.string(rec, "category", at); !category)
      ok = false;
    else if (category->empty()) {
      f_.problem(at + ".category", "expected a category name, got an empty string");
      ok = false;
    } else
      set.category = *category;
    if (const auto hand = f_.string(rec, "hand", at); !hand)
      ok = false;
    else if (*hand != "left" && *hand != "right") {
      f_.problem(at + ".hand", "expected \"left\" or \"right\", got " + describe(rec["hand"]));
      ok = false;
    } else
      set.hand = *hand;
    if (const auto samples = f_.integer(rec, "samples", at); !samples)
      ok = false;
    else if (*samples < 1) {
      f_.problem(at + ".samples",
                 "expected the number of poses clustered, >= 1, got " + std::to_string(*samples));
      ok = false;
    } else
      set.samples = std::size_t(*samples);
    ok &= read_poses(rec, at, set);
    if (!ok) return;
    std::size_t members = 0;
    for (const GraspPrior& p : set.poses) members += p.members;
    if (members != set.samples)
      f_.problem(at + ".poses", "expected the poses' members to add up to samples (" +
                                    std::to_string(set.samples) + "), got " +
                                    std::to_string(members));
    if (!seen_.insert({set.category, set.hand}).second)
      f_.problem(at, "a second entry for category \"" + set.category + "\", hand " + set.hand +
                         "; expected one per category and hand");
    out_.sets.push_back(std::move(set));
  }

  bool read_poses(const json& rec, const std::string& at, GraspPriorSet& set) {
    const json* poses = f_.member(rec, "poses", at, true);
    if (!poses) return false;
    if (!poses->is_array() || poses->empty()) {
      f_.problem(
          at + ".poses",
          "expected a non-empty array of {T_hand_from_object, members}, got " + describe(*poses));
      return false;
    }
    bool ok = true;
    for (std::size_t i = 0; i < poses->size(); ++i) {
      const std::string pat = index_path(at + ".poses", i);
      const json& p = (*poses)[i];
      if (!p.is_object()) {
        f_.problem(pat, "expected an object {T_hand_from_object, members}, got " + describe(p));
        ok = false;
        continue;
      }
      f_.unknown_members(p, pat, {"T_hand_from_object", "members"}, out_.warnings);
      std::optional<Matrix4> t;
      if (const json* m = f_.member(p, "T_hand_from_object", pat, true))
        t = f_.rigid(*m, pat + ".T_hand_from_object");
      const auto members = f_.integer(p, "members", pat);
      if (members && *members < 1)
        f_.problem(pat + ".members",
                   "expected the cluster's sample count, >= 1, got " + std::to_string(*members));
      if (!t || !members || *members < 1) {
        ok = false;
        continue;
      }
      set.poses.push_back({object_in_hand(*t), std::size_t(*members)});
    }
    return ok;
  }

  Problems problems_;
  JsonFields f_;
  GraspPriors out_;
  std::set<std::pair<std::string, std::string>> seen_;
};

}  // namespace

json grasp_priors_json(const GraspPriors& priors) {
  json sets = json::array();
  for (const GraspPriorSet& s : priors.sets) {
    json poses = json::array();
    for (const GraspPrior& p : s.poses)
      poses.push_back({{"T_hand_from_object", matrix4(p.pose)}, {"members", p.members}});
    sets.push_back(
        {{"category", s.category}, {"hand", s.hand}, {"samples", s.samples}, {"poses", poses}});
  }
  const bool palm = priors.frame == PriorFrame::Palm;
  return {{"copvk_priors", palm ? json(1.1) : json(1)},
          {"frame", palm ? "palm" : "hand"},
          {"hand_frame", priors.hand_frame},
          {"priors", sets}};
}

void write_grasp_priors(const fs::path& file, const GraspPriors& priors) {
  io::write_text_file_atomic(file, grasp_priors_json(priors).dump(1) + "\n");
}

GraspPriors read_grasp_priors(const fs::path& file) {
  const json doc = read_json_file(file, "priors file");
  return PriorsReader(file).read(doc, "invalid priors file " + file.string());
}

}  // namespace copvk::hit
