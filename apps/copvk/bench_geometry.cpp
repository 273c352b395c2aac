#include "bench_geometry.h"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "bench_timing.h"
#include "copvk/engine/context.h"
#include "copvk/engine/geometry_energies.h"
#include "copvk/optim/mesh_normals.h"
#include "io/triangle_mesh.h"

namespace copvk::cli {
namespace {

struct GeometryBenchOptions {
  std::string mesh;
  std::vector<std::uint32_t> frames{15, 30, 60, 120};
  std::uint32_t inits = 10;
  std::uint32_t contacts = 214;
  int repeat = 3;
  std::string device;
};

// A grasp-like hand: C contact vertices in 8 regions on a shell 2-8 mm outside the object's
// bounding sphere, normals pointing inwards, jittering by 2 mm from frame to frame; poses near
// identity. Fixed seed.
HandContacts bench_hand(const io::TriangleMesh& mesh, std::uint32_t frames, std::uint32_t C) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (std::size_t i = 0; i < mesh.vertices.size(); i += 3) {
    Eigen::Vector3f p(mesh.vertices[i], mesh.vertices[i + 1], mesh.vertices[i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3f centre = (lo + hi) / 2;
  const float radius = (hi - lo).norm() / 2;
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0, 1);
  std::uniform_real_distribution<float> gap(0.002f, 0.008f);
  HandContacts hand;
  hand.frames = frames;
  for (std::uint32_t r = 0; r <= 8; ++r) hand.region_offsets.push_back(r * C / 8);
  std::vector<Eigen::Vector3f> dirs(C);
  std::vector<float> gaps(C);
  for (std::uint32_t c = 0; c < C; ++c) {
    dirs[c] = Eigen::Vector3f(n(rng), n(rng), n(rng)).normalized();
    gaps[c] = gap(rng);
  }
  for (std::uint32_t t = 0; t < frames; ++t) {
    for (std::uint32_t c = 0; c < C; ++c) {
      const Eigen::Vector3f p =
          centre + dirs[c] * (radius + gaps[c]) + 0.002f * Eigen::Vector3f(n(rng), n(rng), n(rng));
      for (int i = 0; i < 3; ++i) {
        hand.positions.push_back(p[i]);
        hand.normals.push_back(-dirs[c][i]);
      }
    }
    hand.frame_weights.push_back(500.0f);
  }
  return hand;
}

void run(const GeometryBenchOptions& o) {
  std::vector<std::string> warnings;
  io::TriangleMesh mesh = io::load_mesh(o.mesh, &warnings);
  ContextOptions options;
  options.device = o.device;
  Context context(options);
  const std::vector<float> normals = angle_weighted_normals(mesh.vertices, mesh.faces);
  GeometryEnergies energies(context, mesh.vertices, normals);
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0, 1);
  for (std::uint32_t T : o.frames) {
    energies.set_hand(bench_hand(mesh, T, o.contacts));
    std::vector<std::array<float, 16>> poses(std::size_t(o.inits) * T);
    for (auto& p : poses) {
      const Eigen::Matrix3f R =
          Eigen::AngleAxisf(0.05f * n(rng), Eigen::Vector3f(n(rng), n(rng), n(rng)).normalized())
              .toRotationMatrix();
      p = {R(0, 0), R(0, 1), R(0, 2), 0.001f * n(rng), R(1, 0), R(1, 1), R(1, 2), 0.001f * n(rng),
           R(2, 0), R(2, 1), R(2, 2), 0.001f * n(rng), 0,       0,       0,       1};
    }
    const std::vector<float> scales(o.inits, 1.0f);
    auto time = [&](GeometryTerms terms) {
      energies.evaluate(poses, scales, terms);  // warm-up
      return median_ms(o.repeat, [&] { energies.evaluate(poses, scales, terms); });
    };
    nlohmann::json line = {{"bench", "geometry"},
                           {"device", context.device_info().name},
                           {"mesh", std::filesystem::path(o.mesh).filename().string()},
                           {"V", energies.vertex_count()},
                           {"contacts", o.contacts},
                           {"K", o.inits},
                           {"T", T},
                           {"stable_grasp_ms", time({true, false, false})},
                           {"push_ms", time({false, true, false})},
                           {"pull_ms", time({false, false, true})},
                           {"all_ms", time({true, true, true})}};
    std::cout << line.dump() << std::endl;
  }
}

}  // namespace

void add_bench_geometry_command(CLI::App& bench) {
  auto o = std::make_shared<GeometryBenchOptions>();
  auto* cmd = bench.add_subcommand(
      "geometry", "E_SG, E_push and E_pull with gradients: ms per evaluation for each T");
  cmd->add_option("--mesh", o->mesh, "Object mesh")->default_val(COPVK_SAMPLE_MESH);
  cmd->add_option("--frames", o->frames, "Frame counts T to time")->delimiter(',');
  cmd->add_option("--inits", o->inits, "Initialisations K")->default_val(10);
  cmd->add_option("--contacts", o->contacts, "Contact vertices C")->default_val(214);
  cmd->add_option("--repeat", o->repeat, "Timed repetitions (median)")->default_val(3);
  cmd->add_option("--device", o->device, "Device index or name substring");
  cmd->callback([o] { run(*o); });
}

}  // namespace copvk::cli
