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
#include "copvk/optim/geometry/mesh_normals.h"
#include "io/triangle_mesh.h"
#include "shipped_data.h"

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

// A grasp-like hand: C contact vertices in 8 compact regions, as a hand's contact regions are:
// 5 fingertip patches (8 mm across) spread over one side of the object, 3 palm patches (25 mm)
// on the other, each around the object vertex that lies farthest in its direction, 2-8 mm off
// the surface along that vertex's normal, normals pointing at the object and tilting outwards
// towards a patch's rim as on a curved finger pad; every vertex
// jittering by 2 mm from frame to frame, frame weights varying as crop focal lengths do.
// Fixed seed.
HandContacts bench_hand(const io::TriangleMesh& mesh, std::span<const float> normals,
                        std::uint32_t frames, std::uint32_t C) {
  const auto vertex = [&](std::size_t v) {
    return Eigen::Vector3f(mesh.vertices[3 * v], mesh.vertices[3 * v + 1],
                           mesh.vertices[3 * v + 2]);
  };
  const std::size_t V = mesh.vertices.size() / 3;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  for (std::size_t v = 0; v < V; ++v) centre += vertex(v) / float(V);
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0, 1);
  std::uniform_real_distribution<float> gap(0.002f, 0.008f);
  HandContacts hand;
  hand.frames = frames;
  for (std::uint32_t r = 0; r <= 8; ++r) hand.region_offsets.push_back(r * C / 8);
  std::vector<Eigen::Vector3f> rest(C), inward(C);
  for (std::uint32_t r = 0; r < 8; ++r) {
    const bool fingertip = r < 5;
    const float azimuth = fingertip ? (float(r) - 2.0f) * 0.5f : 3.1416f + (float(r) - 6.0f) * 0.6f;
    const Eigen::Vector3f axis(std::cos(azimuth), std::sin(azimuth), fingertip ? 0.2f : -0.2f);
    std::size_t anchor = 0;
    for (std::size_t v = 1; v < V; ++v)
      if ((vertex(v) - centre).dot(axis) > (vertex(anchor) - centre).dot(axis)) anchor = v;
    const Eigen::Vector3f normal =
        Eigen::Vector3f(normals[3 * anchor], normals[3 * anchor + 1], normals[3 * anchor + 2])
            .normalized();
    const float patch = fingertip ? 0.004f : 0.0125f;
    for (std::uint32_t c = hand.region_offsets[r]; c < hand.region_offsets[r + 1]; ++c) {
      Eigen::Vector3f spread = patch * Eigen::Vector3f(n(rng), n(rng), n(rng));
      spread -= spread.dot(normal) * normal;
      rest[c] = vertex(anchor) + spread + gap(rng) * normal;
      // Curved pads: normals tilt with the distance from the patch centre, up to ~40 degrees.
      inward[c] = (-normal + spread / (1.5f * patch)).normalized();
    }
  }
  for (std::uint32_t t = 0; t < frames; ++t) {
    for (std::uint32_t c = 0; c < C; ++c) {
      const Eigen::Vector3f p = rest[c] + 0.002f * Eigen::Vector3f(n(rng), n(rng), n(rng));
      for (int i = 0; i < 3; ++i) {
        hand.positions.push_back(p[i]);
        hand.normals.push_back(inward[c][i]);
      }
    }
    hand.frame_weights.push_back(500.0f + 100.0f * std::sin(0.3f * float(t)));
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
    energies.set_hand(bench_hand(mesh, normals, T, o.contacts));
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
  cmd->add_option("--mesh", o->mesh, "Object mesh")
      ->default_val(shipped_file("sample_mug.obj").string());
  cmd->add_option("--frames", o->frames, "Frame counts T to time")->delimiter(',');
  cmd->add_option("--inits", o->inits, "Initialisations K")->default_val(10);
  cmd->add_option("--contacts", o->contacts, "Contact vertices C")->default_val(214);
  cmd->add_option("--repeat", o->repeat, "Timed repetitions (median)")->default_val(3);
  cmd->add_option("--device", o->device, "Device index or name substring");
  cmd->callback([o] { run(*o); });
}

}  // namespace copvk::cli
