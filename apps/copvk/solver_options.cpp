#include "solver_options.h"

#include <map>

#include "copvk/engine/error.h"

namespace copvk::cli {
namespace {

template <typename T>
T parse_choice(const std::string& option, const std::string& text,
               const std::map<std::string, T>& choices) {
  const auto it = choices.find(text);
  if (it != choices.end()) return it->second;
  std::string names;
  for (const auto& [name, value] : choices) names += (names.empty() ? "" : ", ") + name;
  fail_input(option + " \"" + text + "\": expected " + names);
}

}  // namespace

cop::CopSettings SolverOptions::parsed() const {
  cop::CopSettings s = settings;
  s.hand_prior.sigma_rad = hand_sigma_deg * 3.141592653589793 / 180;
  s.correct_hand =
      parse_choice<bool>("--correct-hand", correct_hand, {{"on", true}, {"off", false}});
  if (paper_energies) {
    s.lambda_phys_unstable.reset();
    s.pull_reach_unstable = 0;
    s.pull_reach_stable = 0;
    s.correct_hand = false;
  }
  s.select = parse_choice<cop::Select>("--select", select,
                                       {{"iou", cop::Select::Iou}, {"mask", cop::Select::Mask}});
  s.order = parse_choice<cop::Order>(
      "--order", order, {{"circle", cop::Order::Circle}, {"forward", cop::Order::Forward}});
  s.into_unstable = parse_choice<cop::IntoUnstable>(
      "--into-unstable", into_unstable,
      {{"rest", cop::IntoUnstable::AtRest}, {"hand", cop::IntoUnstable::WithHand}});
  s.unseen_hand = parse_choice<cop::UnseenHand>(
      "--unseen-hand", unseen_hand,
      {{"fit", cop::UnseenHand::Fit}, {"interpolate", cop::UnseenHand::Interpolate}});
  s.tracked_start =
      parse_choice<bool>("--tracked-start", tracked_start, {{"on", true}, {"off", false}});
  s.static_starts = parse_choice<cop::StaticStarts>(
      "--static-starts", static_starts,
      {{"resting", cop::StaticStarts::Resting}, {"paper", cop::StaticStarts::Paper}});
  s.scale = parse_choice<cop::ScaleMode>("--scale", scale,
                                         {{"auto", cop::ScaleMode::Auto},
                                          {"optimise", cop::ScaleMode::Optimise},
                                          {"fixed", cop::ScaleMode::Fixed}});
  return s;
}

nlohmann::json SolverOptions::to_json() const {
  const cop::CopSettings& s = settings;
  return {{"iters", s.iterations},
          {"lr", s.learning_rate},
          {"frames", s.frames},
          {"lambda_sg", s.lambda_sg},
          {"lambda_phys", s.lambda_phys},
          {"lambda_phys_unstable",
           paper_energies ? s.lambda_phys : s.lambda_phys_unstable.value_or(s.lambda_phys)},
          {"paper_energies", paper_energies},
          {"lambda_smooth", s.lambda_smooth},
          {"pull_reach_unstable", s.pull_reach_unstable},
          {"pull_reach_stable", paper_energies ? 0.0 : s.pull_reach_stable},
          {"select", select},
          {"order", order},
          {"into_unstable", into_unstable},
          {"unseen_hand", unseen_hand},
          {"tracked_start", tracked_start},
          {"static_starts", static_starts},
          {"static_yaws", s.static_yaws},
          {"starts", s.spread_starts},
          {"mask_fit_iters", s.mask_fit_iterations},
          {"unstable_sg", s.unstable_sg},
          {"correct_hand", paper_energies ? "off" : correct_hand},
          {"hand_prior_weight", s.hand_prior.weight},
          {"hand_sigma_m", s.hand_prior.sigma_m},
          {"hand_sigma_deg", hand_sigma_deg},
          {"scale", scale},
          {"render_size", s.render_size},
          {"sigma_start_256", s.sigma_start_256},
          {"sigma_end_256", s.sigma_end_256},
          {"coarse_size", cop::coarse_render_size(s)},
          {"coarse_at", s.coarse_fraction},
          {"coarse_mesh", s.coarse_mesh_fraction},
          {"keep", s.keep},
          {"prune_at", s.prune_fraction}};
}

void add_solver_options(CLI::App& cmd, SolverOptions& o) {
  cop::CopSettings& s = o.settings;
  cmd.add_option("--iters", s.iterations, "Adam steps per segment visit")
      ->check(CLI::Range(0, 100000));
  cmd.add_option("--lr", s.learning_rate, "Adam's learning rate")->check(CLI::PositiveNumber);
  cmd.add_option("--frames", s.frames, "Frames sampled per segment");
  cmd.add_option("--lambda-sg", s.lambda_sg, "Weight on E_SG (the paper's is 1)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--lambda-phys", s.lambda_phys, "Weight on E_push and E_pull (times 0.1)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--lambda-phys-unstable", s.lambda_phys_unstable,
                 "Weight on E_push and E_pull in unstable segments (default 0; "
                 "--paper-energies: --lambda-phys)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_flag("--paper-energies", o.paper_energies,
               "The paper's energies everywhere: E_push and E_pull at --lambda-phys in unstable "
               "segments too, E_pull without a reach, no hand correction (overrides "
               "--lambda-phys-unstable, the pull reaches and --correct-hand)");
  cmd.add_option("--correct-hand", o.correct_hand,
                 "Stable grasps: the object rigid in a hand whose estimated pose is corrected "
                 "per frame (on), or a pose per frame held by E_SG alone (off; the paper's)");
  cmd.add_option("--hand-prior", s.hand_prior.weight,
                 "Weight of the Gaussian prior on the hand's corrections")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--hand-sigma-m", s.hand_prior.sigma_m,
                 "Standard deviation of the hand estimate's wrist position (metres)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--hand-sigma-deg", o.hand_sigma_deg,
                 "Standard deviation of the hand estimate's rotation (degrees)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--pull-reach-unstable", s.pull_reach_unstable,
                 "In unstable segments, fingertips farther than this off the object (metres) "
                 "are not pulled onto it (0: no limit, the paper's E_pull)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--pull-reach-stable", s.pull_reach_stable,
                 "In stable grasps, fingertips farther than this off the object (metres) are "
                 "not pulled onto it (default 0.01; 0: no limit, the paper's E_pull)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--lambda-smooth", s.lambda_smooth,
                 "HOMan's weight on the object's temporal smoothness (per m^2)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--select", o.select, "Best initialisation by mean IoU (iou) or E_mask (mask)");
  cmd.add_option("--order", o.order, "Segment visiting order: circle or forward");
  cmd.add_option("--into-unstable", o.into_unstable,
                 "Static pose into the next unstable segment: the object at rest (rest) or "
                 "moving with the hand (hand; the released code)");
  cmd.add_option("--unseen-hand", o.unseen_hand,
                 "Frames of hand segments where the hand is not seen: fitted to the object mask "
                 "from their neighbours (fit) or interpolated (interpolate)");
  cmd.add_option("--tracked-start", o.tracked_start,
                 "A stable grasp also starts from the static pose beyond its unstable "
                 "neighbour, followed by the masks (on) or not (off)");
  cmd.add_option("--static-starts", o.static_starts,
                 "Static segments start on the mesh's likely resting faces, depth from the masks' "
                 "size (resting), or with its z axis up, 0.5 m off (the paper's)");
  cmd.add_option("--static-yaws", s.static_yaws,
                 "Turns about the world's up per resting orientation of a static start")
      ->check(CLI::Range(1, 64));
  cmd.add_option("--starts", s.spread_starts,
                 "Stable grasps without priors: rotations spread over SO(3) about the palm")
      ->check(CLI::Range(1, 512));
  cmd.add_option("--mask-fit-iters", s.mask_fit_iterations,
                 "Adam steps per frame fitted to its mask alone")
      ->check(CLI::Range(0, 100000));
  cmd.add_flag("--unstable-sg", s.unstable_sg, "E_SG in unstable segments too");
  cmd.add_option("--scale", o.scale, "Object scale: auto, optimise or fixed");
  cmd.add_option("--render-size", s.render_size, "Crop render size R")->check(CLI::Range(16, 1024));
  cmd.add_option("--sigma-start", s.sigma_start_256,
                 "Soft-silhouette blur at the first step, px^2 at R = 256")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--sigma-end", s.sigma_end_256,
                 "Blur at the last step (falls geometrically), px^2 at R = 256")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--coarse-size", s.coarse_render_size,
                 "Render size of the first --coarse-at of the steps (default: half the render "
                 "size; 0: none)")
      ->check(CLI::Range(0, 1024));
  cmd.add_option("--coarse-at", s.coarse_fraction, "Fraction of the steps rendered coarse")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--coarse-mesh", s.coarse_mesh_fraction,
                 "Fraction of the object's faces the coarse steps keep (1: the full mesh)")
      ->check(CLI::Range(0.01, 1.0));
  cmd.add_option("--keep", s.keep,
                 "Initialisations kept after --prune-at of the steps (0: all run to the end)");
  cmd.add_option("--prune-at", s.prune_fraction, "Fraction of the steps before dropping")
      ->check(CLI::Range(0.0, 1.0));
}

}  // namespace copvk::cli
