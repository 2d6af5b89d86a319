#pragma once
/// render/MeshData: a kite as the renderer draws it — a triangle mesh in the kite's
/// body frame with its own texture. The built-in kites become one with
/// makeSailMesh(); an imported (painted) kite mesh arrives the same way. Each frame
/// the frame's bow from the snapshot's sail grid is added to every vertex
/// (bowVertices), so a mesh bends exactly as the simulated sail does.

#include "tako/core/Math.h"
#include "tako/core/Result.h"
#include "tako/render/Image.h"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace tako::aero {
struct KiteDef;
}

namespace tako::render {

using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;

/// A triangle mesh in the kite body frame (docs/DESIGN.md: x across the span, y up the
/// chord, z along the normal, origin at the centre of gravity).
struct MeshData {
  std::vector<Vec3f> positionsBodyM;  ///< vertex positions, flat (unbowed) (m, body)
  std::vector<Vec3f> normalsBody;     ///< unit vertex normals (body)
  std::vector<Vec2f> uv;              ///< texture coordinates, (0, 0) at the image's top-left
  std::vector<Rgba8> colours;         ///< vertex colour, multiplies the texture
  std::vector<std::uint32_t> indices; ///< triangles, three per face
  Image texture;                      ///< RGBA8; alpha < 0.5 is cut out; empty: white
};

/// Checks sizes, index range and finiteness; the error names the mesh and what is wrong.
Status validate(const MeshData& mesh, const std::string& name);

/// The sail grid of one snapshot kite: n × n body-frame points (flat outline + bow)
/// over the flat rectangle [flatMin, flatMax] (m, body x–y).
struct SailGridView {
  int n = 0;
  std::span<const Vec3> pointsBodyM;  ///< index ix + n·iy
  Vec2 flatMinBodyM = Vec2::Zero();
  Vec2 flatMaxBodyM = Vec2::Zero();
};

/// The bow (bowed grid point − flat grid point, m, body) at body (x, y), bilinear over
/// the grid's cells and clamped to its edge outside it.
Vec3 bowAt(const SailGridView& grid, double xBodyM, double yBodyM);

/// Bows every vertex of `mesh` by the grid's bow at its flat (x, y) and recomputes
/// area-weighted normals. Outputs are resized to the vertex count (no allocation when
/// they already have it).
void bowVertices(const MeshData& mesh, const SailGridView& grid, std::vector<Vec3f>& positionsBodyM,
                 std::vector<Vec3f>& normalsBody);

/// The built-in kite as a mesh: an n × n vertex plane over the outline's bounding box
/// (body frame: file frame minus the centre of gravity), uv over the box, white vertex
/// colour, the given texture (its alpha carries the outline's shape).
MeshData makeSailMesh(const aero::KiteDef& def, int n, Image texture);

}  // namespace tako::render
