#include "tako/assets/KiteMesh.h"

#include "Bake.h"
#include "tako/assets/MeshImport.h"
#include "tako/assets/ScenarioLoader.h"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cstring>
#include <memory>

namespace tako::assets {
namespace {

// The largest texture side the kites carry: 2048 px over a 2 m kite is 1 mm per pixel.
constexpr int kMaxTexturePx = 2048;

aiVector3D toAi(const Vec3& v) { return {static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()), static_cast<ai_real>(v.z())}; }

}  // namespace

Status KiteMesh::validate(const std::string& label) const {
  const std::size_t n = positionsM.size();
  if (n == 0 || indices.empty() || indices.size() % 3 != 0) return makeError(label, "", "the mesh has no triangles");
  if (normals.size() != n || uv.size() != n || colours.size() != n)
    return makeError(label, "", "the mesh's vertex arrays differ in length");
  for (std::uint32_t i : indices)
    if (i >= n) return makeError(label, "", "a triangle refers to vertex " + std::to_string(i) + " of " + std::to_string(n));
  if (texture.empty() || texture.rgba.size() != static_cast<std::size_t>(texture.width) * static_cast<std::size_t>(texture.height) * 4)
    return makeError(label, "", "the mesh has no texture");
  return Status::success();
}

Status writeKiteGlb(const KiteMesh& mesh, const std::filesystem::path& path) {
  TAKO_TRY(mesh.validate(path.string()));
  auto png = encodePng(mesh.texture);
  if (!png.ok()) return makeError(path.string(), "", png.error().message);

  // Why: aiScene owns and frees everything it points to with delete/delete[], so every
  // part is allocated the way its destructor expects.
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("kite");
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};

  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
  aiMaterial& mat = *scene->mMaterials[0];
  const aiString matName("painted paper");
  mat.AddProperty(&matName, AI_MATKEY_NAME);
  const aiColor4D white(1, 1, 1, 1);
  mat.AddProperty(&white, 1, AI_MATKEY_BASE_COLOR);
  mat.AddProperty(&white, 1, AI_MATKEY_COLOR_DIFFUSE);
  const int twoSided = 1;
  mat.AddProperty(&twoSided, 1, AI_MATKEY_TWOSIDED);
  const aiString texRef("*0");
  mat.AddProperty(&texRef, AI_MATKEY_TEXTURE(aiTextureType_BASE_COLOR, 0));
  mat.AddProperty(&texRef, AI_MATKEY_TEXTURE(aiTextureType_DIFFUSE, 0));

  scene->mNumTextures = 1;
  scene->mTextures = new aiTexture*[1]{new aiTexture()};
  aiTexture& tex = *scene->mTextures[0];
  tex.mWidth = static_cast<unsigned>(png->size());
  tex.mHeight = 0;
  tex.pcData = new aiTexel[(png->size() + sizeof(aiTexel) - 1) / sizeof(aiTexel)];
  std::memcpy(tex.pcData, png->data(), png->size());
  std::strncpy(tex.achFormatHint, "png", sizeof(tex.achFormatHint) - 1);

  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh*[1]{new aiMesh()};
  aiMesh& m = *scene->mMeshes[0];
  m.mName = aiString("sail");
  m.mMaterialIndex = 0;
  m.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  const auto n = static_cast<unsigned>(mesh.positionsM.size());
  m.mNumVertices = n;
  m.mVertices = new aiVector3D[n];
  m.mNormals = new aiVector3D[n];
  m.mTextureCoords[0] = new aiVector3D[n];
  m.mNumUVComponents[0] = 2;
  m.mColors[0] = new aiColor4D[n];
  for (unsigned i = 0; i < n; ++i) {
    m.mVertices[i] = toAi(mesh.positionsM[i]);
    m.mNormals[i] = toAi(mesh.normals[i]);
    m.mTextureCoords[0][i] = aiVector3D(static_cast<ai_real>(mesh.uv[i].x()), static_cast<ai_real>(mesh.uv[i].y()), 0);
    const Vec4& c = mesh.colours[i];
    m.mColors[0][i] = aiColor4D(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), static_cast<float>(c[3]));
  }
  m.mNumFaces = static_cast<unsigned>(mesh.triangleCount());
  m.mFaces = new aiFace[m.mNumFaces];
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    m.mFaces[f].mNumIndices = 3;
    m.mFaces[f].mIndices = new unsigned[3]{mesh.indices[3 * f], mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]};
  }

  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), "glb2", path.string()) != AI_SUCCESS)
    return makeError(path.string(), "", std::string("assimp could not write the .glb: ") + exporter.GetErrorString());
  return Status::success();
}

Result<KiteMesh> readKiteGlb(const std::filesystem::path& path) {
  auto src = readMeshFile(path);
  if (!src.ok()) return src.error();
  KiteMesh out;
  out.positionsM = src->positions;
  out.normals = src->normals;
  out.colours = src->colours;
  out.indices = src->indices;
  std::vector<bool> used(src->materials.size(), false);
  for (std::uint32_t m : src->triangleMaterial) used[m] = true;
  const auto usedCount = std::count(used.begin(), used.end(), true);
  const auto first = static_cast<std::size_t>(std::find(used.begin(), used.end(), true) - used.begin());
  if (usedCount == 1 && src->materials[first].texture) {
    // One textured material (what the importer and kitegen write): keep it as painted.
    const SourceMaterial& mat = src->materials[first];
    out.uv = src->uv;
    out.texture = *mat.texture;
    if (mat.baseColour != Vec4::Ones())
      for (std::size_t k = 0; k < out.texture.rgba.size(); ++k)
        out.texture.rgba[k] = static_cast<std::uint8_t>(std::lround(out.texture.rgba[k] * mat.baseColour[static_cast<Eigen::Index>(k % 4)]));
  } else {
    // Several materials, or none textured: bake them into one picture over the outline.
    Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const Vec3& p : out.positionsM) lo = lo.cwiseMin(p.head<2>()), hi = hi.cwiseMax(p.head<2>());
    if (!((hi - lo).minCoeff() > 0.0)) return makeError(path.string(), "", "the mesh has no extent in the sail plane (x, y)");
    int longSide = 256;
    for (const auto& mat : src->materials)
      if (mat.texture) longSide = std::max({longSide, mat.texture->width, mat.texture->height});
    out.texture = detail::bakeTexture(*src, out.positionsM, lo, hi, std::min(longSide, kMaxTexturePx));
    out.uv.clear();
    for (const Vec3& p : out.positionsM) out.uv.push_back(detail::planarUv(p, lo, hi));
  }
  TAKO_TRY(out.validate(path.string()));
  return out;
}

Result<KiteMesh> loadKiteMesh(const std::filesystem::path& glbPath, const aero::KiteDef& def) {
  auto mesh = readKiteGlb(glbPath);
  if (!mesh.ok()) return mesh.error();
  // Why: the .glb is in the kite file's frame; the body frame's origin is the CG (DESIGN.md "Coordinates").
  const aero::KiteMassProperties mass = aero::computeMassProperties(def);
  for (Vec3& p : mesh->positionsM) p = aero::fileToBody(mass, p);
  return mesh;
}

std::filesystem::path kiteMeshPath(const std::string& name) {
  std::filesystem::path p = kitePath(name);
  return p.replace_extension(".glb");
}

Result<KiteMesh> loadKiteMeshNamed(const std::string& name) {
  auto def = loadKite(name);
  if (!def.ok()) return def.error();
  const auto path = kiteMeshPath(name);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return makeError(path.string(), "", "kite \"" + name + "\" has no mesh (expected " + path.string() + ")");
  return loadKiteMesh(path, *def);
}

}  // namespace tako::assets
