#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "copvk/engine/error.h"
#include "io/atomic_file.h"
#include "io/mano_io.h"
#include "mano_regions.h"

namespace copvk::cli {

void add_mano_topology_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("mano-topology",
                                 "Write a HIT bundle's hand_topology.json for a MANO model "
                                 "(converted by scripts/mano_to_npz.py)");
  auto model = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("hand_topology.json");
  cmd->add_option("MODEL", *model, "MANO model .npz")->required();
  cmd->add_option("-o,--out", *out, "Output file")->capture_default_str();
  cmd->callback([model, out] {
    const ManoModel m = io::load_mano_npz(*model);
    const auto regions = nlohmann::json::parse(mano_contact_regions_json());
    for (const auto& region : regions["contact_regions"])
      for (const auto& v : region)
        if (v.get<std::size_t>() >= m.vertex_count())
          fail_input(*model + ": the model has " + std::to_string(m.vertex_count()) +
                     " vertices; MANO's contact regions use vertex " + v.dump() +
                     " (expected MANO's 778)");
    nlohmann::json faces = nlohmann::json::array();
    for (std::size_t i = 0; i + 2 < m.faces.size(); i += 3)
      faces.push_back({m.faces[i], m.faces[i + 1], m.faces[i + 2]});
    const nlohmann::json topology = {{"faces", faces},
                                     {"contact_regions", regions["contact_regions"]},
                                     {"fingertip_regions", regions["fingertip_regions"]}};
    io::write_text_file_atomic(*out, topology.dump() + "\n");
    std::cout << "wrote " << *out << ": " << faces.size() << " faces, "
              << regions["contact_regions"].size() << " contact regions\n";
  });
}

}  // namespace copvk::cli
