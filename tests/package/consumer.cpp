// Renders one triangle through an installed copvk and checks the silhouette covers its centre.
#include <copvk/engine/context.h>
#include <copvk/engine/silhouette_renderer.h>

#include <cstdio>
#include <vector>

int main() {
  copvk::Context context;
  std::vector<float> vertices = {-0.1f, -0.1f, 0.0f, 0.1f, -0.1f, 0.0f, 0.0f, 0.1f, 0.0f};
  std::vector<std::uint32_t> faces = {0, 1, 2};
  copvk::RenderSettings settings;
  settings.width = settings.height = 32;
  copvk::SilhouetteRenderer renderer(context, vertices, faces, settings);
  copvk::View view;
  view.T_camera_from_object = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1};
  view.K = {60, 60, 16, 16};
  auto silhouette = renderer.render(std::vector<copvk::View>{view});
  std::printf("centre S = %f\n", silhouette[16 * 32 + 16]);
  return silhouette[16 * 32 + 16] > 0.9f ? 0 : 1;
}
