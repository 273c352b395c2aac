#include <cstdio>
#include <string>

#include "io/atomic_file.h"
#include "io/triangle_mesh.h"

namespace copvk::io {

void write_obj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  std::string text = "# written by copvk\n";
  char line[128];
  for (std::size_t i = 0; i < mesh.vertices.size(); i += 3) {
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", mesh.vertices[i], mesh.vertices[i + 1],
                  mesh.vertices[i + 2]);
    text += line;
  }
  for (std::size_t i = 0; i < mesh.faces.size(); i += 3) {
    std::snprintf(line, sizeof line, "f %u %u %u\n", mesh.faces[i] + 1, mesh.faces[i + 1] + 1,
                  mesh.faces[i + 2] + 1);
    text += line;
  }
  write_text_file_atomic(path, text);
}

}  // namespace copvk::io
