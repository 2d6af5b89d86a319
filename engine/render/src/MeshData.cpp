#include "tako/render/MeshData.h"

#include "tako/aero/KiteDef.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace tako::render {

Status validate(const MeshData& mesh, const std::string& name) {
  const std::size_t n = mesh.positionsBodyM.size();
  if (n == 0) return makeError(name, "positions", "a kite mesh needs at least one triangle");
  if (mesh.normalsBody.size() != n || mesh.uv.size() != n || mesh.colours.size() != n)
    return makeError(name, "vertices", "positions, normals, uv and colours must have the same count (" + std::to_string(n) + ")");
  if (mesh.indices.empty() || mesh.indices.size() % 3 != 0)
    return makeError(name, "indices", "expected a non-empty multiple of 3 indices, got " + std::to_string(mesh.indices.size()));
  for (std::uint32_t i : mesh.indices)
    if (i >= n) return makeError(name, "indices", "index " + std::to_string(i) + " is past the last vertex (" + std::to_string(n - 1) + ")");
  for (std::size_t i = 0; i < n; ++i)
    if (!mesh.positionsBodyM[i].allFinite() || !mesh.normalsBody[i].allFinite() || !mesh.uv[i].allFinite())
      return makeError(name, "vertices[" + std::to_string(i) + "]", "not a finite number");
  if (!mesh.texture.empty() && mesh.texture.rgba.size() != static_cast<std::size_t>(mesh.texture.width) * static_cast<std::size_t>(mesh.texture.height) * 4)
    return makeError(name, "texture", "pixel data does not match width × height × 4");
  return Status::success();
}

Vec3 bowAt(const SailGridView& grid, double xBodyM, double yBodyM) {
  const int n = grid.n;
  if (n < 2 || grid.pointsBodyM.size() < static_cast<std::size_t>(n * n)) return Vec3::Zero();
  const Vec2 size = grid.flatMaxBodyM - grid.flatMinBodyM;
  // Fractional grid coordinates, clamped so a vertex past the outline keeps the edge's bow.
  const double fx = std::clamp(size.x() > 0.0 ? (xBodyM - grid.flatMinBodyM.x()) / size.x() : 0.0, 0.0, 1.0) * (n - 1);
  const double fy = std::clamp(size.y() > 0.0 ? (yBodyM - grid.flatMinBodyM.y()) / size.y() : 0.0, 0.0, 1.0) * (n - 1);
  const int ix = std::min(static_cast<int>(fx), n - 2), iy = std::min(static_cast<int>(fy), n - 2);
  const double tx = fx - ix, ty = fy - iy;
  // Bow of one grid point: its bowed position minus where the flat grid puts it.
  auto bow = [&](int jx, int jy) {
    const Vec3 flat(grid.flatMinBodyM.x() + size.x() * jx / (n - 1), grid.flatMinBodyM.y() + size.y() * jy / (n - 1), 0.0);
    return Vec3(grid.pointsBodyM[static_cast<std::size_t>(jx + n * jy)] - flat);
  };
  return (1 - tx) * (1 - ty) * bow(ix, iy) + tx * (1 - ty) * bow(ix + 1, iy) + (1 - tx) * ty * bow(ix, iy + 1) +
         tx * ty * bow(ix + 1, iy + 1);
}

void bowVertices(const MeshData& mesh, const SailGridView& grid, std::vector<Vec3f>& positionsBodyM,
                 std::vector<Vec3f>& normalsBody) {
  const std::size_t n = mesh.positionsBodyM.size();
  positionsBodyM.resize(n);
  normalsBody.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f& p = mesh.positionsBodyM[i];
    positionsBodyM[i] = p + bowAt(grid, p.x(), p.y()).cast<float>();
  }
  // Normals of the bent surface: area-weighted face normals, oriented like the flat ones.
  for (auto& v : normalsBody) v.setZero();
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    const Vec3f face = (positionsBodyM[b] - positionsBodyM[a]).cross(positionsBodyM[c] - positionsBodyM[a]);
    normalsBody[a] += face;
    normalsBody[b] += face;
    normalsBody[c] += face;
  }
  for (std::size_t i = 0; i < n; ++i) {
    Vec3f& v = normalsBody[i];
    const float len = v.norm();
    v = len > 1e-12f ? Vec3f(v / len) : mesh.normalsBody[i];
    if (v.dot(mesh.normalsBody[i]) < 0.0f) v = -v;
  }
}

MeshData makeSailMesh(const aero::KiteDef& def, int n, Image texture) {
  n = std::max(n, 2);
  const aero::Outline outline = aero::outlineOf(def);
  const aero::KiteMassProperties mass = aero::computeMassProperties(def);
  const Vec2 minBody = outline.minM - mass.cgM.head<2>(), maxBody = outline.maxM - mass.cgM.head<2>();
  MeshData mesh;
  const std::size_t count = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  mesh.positionsBodyM.reserve(count);
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const double fx = static_cast<double>(ix) / (n - 1), fy = static_cast<double>(iy) / (n - 1);
      mesh.positionsBodyM.emplace_back(static_cast<float>(minBody.x() + fx * (maxBody.x() - minBody.x())),
                                       static_cast<float>(minBody.y() + fy * (maxBody.y() - minBody.y())), 0.0f);
      // The image's top row is the kite's top edge (+y).
      mesh.uv.emplace_back(static_cast<float>(fx), static_cast<float>(1.0 - fy));
      mesh.normalsBody.emplace_back(0.0f, 0.0f, 1.0f);
      mesh.colours.push_back({255, 255, 255, 255});
    }
  for (int iy = 0; iy + 1 < n; ++iy)
    for (int ix = 0; ix + 1 < n; ++ix) {
      const auto i = static_cast<std::uint32_t>(ix + n * iy);
      const auto nn = static_cast<std::uint32_t>(n);
      mesh.indices.insert(mesh.indices.end(), {i, i + 1, i + nn + 1, i, i + nn + 1, i + nn});
    }
  mesh.texture = std::move(texture);
  return mesh;
}

}  // namespace tako::render
