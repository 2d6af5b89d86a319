#include "KiteLooks.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace tako::game {

render::MeshData toRenderMesh(const assets::KiteMesh& mesh) {
  render::MeshData out;
  out.positionsBodyM.reserve(mesh.positionsM.size());
  for (const Vec3& p : mesh.positionsM) out.positionsBodyM.push_back(p.cast<float>());
  out.normalsBody.reserve(mesh.normals.size());
  for (const Vec3& n : mesh.normals) out.normalsBody.push_back(n.cast<float>());
  // Why: assets keeps textures bottom row first with v up (glTF after assimp's flip);
  // the renderer keeps row 0 at the top with (0, 0) at the top-left. Flipping both the
  // rows and v keeps every texel where the painter put it.
  out.uv.reserve(mesh.uv.size());
  for (const Vec2& t : mesh.uv) out.uv.emplace_back(static_cast<float>(t.x()), static_cast<float>(1.0 - t.y()));
  const auto byte = [](double c) { return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(c, 0.0, 1.0))); };
  out.colours.reserve(mesh.colours.size());
  for (const Vec4& c : mesh.colours) out.colours.push_back({byte(c[0]), byte(c[1]), byte(c[2]), byte(c[3])});
  out.indices = mesh.indices;
  const assets::Image& image = mesh.texture;
  out.texture.width = image.width;
  out.texture.height = image.height;
  out.texture.rgba.resize(image.rgba.size());
  const std::size_t rowBytes = static_cast<std::size_t>(image.width) * 4;
  for (int y = 0; y < image.height; ++y) {
    const auto* src = image.rgba.data() + rowBytes * static_cast<std::size_t>(image.height - 1 - y);
    std::copy(src, src + rowBytes, out.texture.rgba.data() + rowBytes * static_cast<std::size_t>(y));
  }
  return out;
}

Result<std::optional<render::MeshData>> loadPaintedKite(const std::string& name, const aero::KiteDef& def) {
  const std::filesystem::path path = assets::kiteMeshPath(name);
  std::error_code ec;
  if (name.empty() || name == "inline" || !std::filesystem::exists(path, ec)) return std::optional<render::MeshData>{};
  auto mesh = assets::loadKiteMesh(path, def);
  if (!mesh.ok()) return mesh.error();
  render::MeshData out = toRenderMesh(*mesh);
  TAKO_TRY(render::validate(out, path.string()));
  return std::optional<render::MeshData>{std::move(out)};
}

}  // namespace tako::game
