#include "tako/assets/MeshImport.h"

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <system_error>

namespace tako::assets {
namespace {

// Why: a texture is either embedded ("*N" or a name assimp can resolve to an embedded
// texture; compressed bytes when mHeight == 0, raw BGRA texels otherwise, STACK.md) or
// a path relative to the mesh file.
Result<Image> loadTexture(const aiScene& scene, const std::string& ref, const std::filesystem::path& meshFile) {
  const std::string label = meshFile.string() + " (texture \"" + ref + "\")";
  if (const aiTexture* tex = scene.GetEmbeddedTexture(ref.c_str())) {
    if (tex->mHeight == 0)
      return decodeImage(reinterpret_cast<const std::uint8_t*>(tex->pcData), tex->mWidth, label);
    Image img;
    img.width = static_cast<int>(tex->mWidth);
    img.height = static_cast<int>(tex->mHeight);
    img.rgba.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        // Raw embedded texels are stored top row first, like every assimp image.
        const aiTexel& t = tex->pcData[static_cast<std::size_t>(y) * tex->mWidth + static_cast<std::size_t>(x)];
        std::uint8_t* p = img.rgba.data() + (static_cast<std::size_t>(img.height - 1 - y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 4;
        p[0] = t.r, p[1] = t.g, p[2] = t.b, p[3] = t.a;
      }
    return img;
  }
  std::filesystem::path file(ref);
  if (file.is_relative()) file = meshFile.parent_path() / file;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return makeError(label, "", "the texture file " + file.string() + " does not exist");
  auto img = readImageFile(file);
  if (!img.ok()) return makeError(label, "", img.error().describe());
  return img;
}

SourceMaterial readMaterial(const aiScene& scene, const aiMaterial& m, const std::filesystem::path& meshFile,
                            std::vector<std::string>& warnings) {
  SourceMaterial out;
  aiString name;
  if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.name = name.C_Str();
  // Why: glTF's baseColorFactor arrives as BASE_COLOR, OBJ's Kd as DIFFUSE; glTF also
  // reports DIFFUSE (STACK.md), so BASE_COLOR is asked first.
  aiColor4D c(1, 1, 1, 1);
  if (m.Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS || m.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS)
    out.baseColour = Vec4(static_cast<double>(c.r), static_cast<double>(c.g), static_cast<double>(c.b), static_cast<double>(c.a));
  float opacity = 1.0f;
  if (m.Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS && opacity < 1.0f && out.baseColour.w() >= 1.0)
    out.baseColour.w() = static_cast<double>(opacity);
  aiString texPath;
  const bool has = m.GetTexture(aiTextureType_BASE_COLOR, 0, &texPath) == AI_SUCCESS ||
                   m.GetTexture(aiTextureType_DIFFUSE, 0, &texPath) == AI_SUCCESS;
  if (has && texPath.length > 0) {
    auto img = loadTexture(scene, texPath.C_Str(), meshFile);
    if (img.ok())
      out.texture = std::move(*img);
    else
      warnings.push_back(img.error().describe() + "; material \"" + out.name + "\" falls back to its base colour");
  }
  return out;
}

// Why: a colour is a fraction of full intensity. Files may hold anything in their
// floats (the mesh fuzz target found colours of 1e30 and NaN accepted, which the baker
// turns into out-of-range texels); each component is kept within [0, 1], a non-finite one
// taken as 1 (no tint), and the file is told about once.
double unitColour(double c, bool& changed) {
  const double kept = std::isfinite(c) ? std::clamp(c, 0.0, 1.0) : 1.0;
  changed = changed || kept != c;
  return kept;
}

Vec4 unitColour(const Vec4& c, bool& changed) {
  return Vec4(unitColour(c.x(), changed), unitColour(c.y(), changed), unitColour(c.z(), changed),
              unitColour(c.w(), changed));
}

}  // namespace

Result<SourceMesh> readMeshFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return makeError(path.string(), "", "the mesh file does not exist");
  Assimp::Importer importer;
  // Why: SortByPType splits meshes that mix points, lines and triangles, so the loop
  // below can skip what is not sail; a file with no triangles at all then gets our
  // "no faces" message rather than assimp's "No meshes remaining".
  const unsigned flags = aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_TransformUVCoords |
                         aiProcess_GenNormals | aiProcess_SortByPType | aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path.string(), flags);
  if (scene == nullptr)
    return makeError(path.string(), "", std::string("assimp cannot read the file: ") + importer.GetErrorString());

  SourceMesh out;
  if (scene->mMetaData != nullptr) {
    double d = 0.0;
    float f = 0.0f;
    if (scene->mMetaData->Get("UnitScaleFactor", d)) out.declaredCmPerUnit = d;
    else if (scene->mMetaData->Get("UnitScaleFactor", f)) out.declaredCmPerUnit = static_cast<double>(f);
  }
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) out.materials.push_back(readMaterial(*scene, *scene->mMaterials[i], path, out.warnings));
  if (out.materials.empty()) out.materials.emplace_back();
  bool colourClamped = false, uvReplaced = false;
  for (SourceMaterial& m : out.materials) m.baseColour = unitColour(m.baseColour, colourClamped);
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh& mesh = *scene->mMeshes[mi];
    if ((mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0 || mesh.mNumFaces == 0) continue;
    ++out.meshCount;
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    const bool colours = mesh.HasVertexColors(0), uvs = mesh.HasTextureCoords(0);
    out.hasVertexColours = out.hasVertexColours || colours;
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      out.positions.emplace_back(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z));
      Vec3 n = Vec3::UnitZ();
      if (mesh.HasNormals()) {
        const aiVector3D& q = mesh.mNormals[v];
        n = Vec3(static_cast<double>(q.x), static_cast<double>(q.y), static_cast<double>(q.z));
        if (!(n.norm() > 0.0) || !n.allFinite()) n = Vec3::UnitZ();
      }
      out.normals.push_back(n.normalized());
      if (uvs) {
        const aiVector3D& t = mesh.mTextureCoords[0][v];
        Vec2 uv(static_cast<double>(t.x), static_cast<double>(t.y));
        // Why: a non-finite texture coordinate would index the texture nowhere.
        if (!uv.allFinite()) {
          uv = Vec2::Zero();
          uvReplaced = true;
        }
        out.uv.push_back(uv);
      } else {
        out.uv.emplace_back(0.0, 0.0);
      }
      if (colours) {
        const aiColor4D& c = mesh.mColors[0][v];
        out.colours.push_back(unitColour(
            Vec4(static_cast<double>(c.r), static_cast<double>(c.g), static_cast<double>(c.b), static_cast<double>(c.a)),
            colourClamped));
      } else {
        out.colours.push_back(Vec4::Ones());
      }
      if (!out.positions.back().allFinite())
        return makeError(path.string(), "mesh " + std::to_string(mi), "vertex " + std::to_string(v) + " is not a finite number");
    }
    const std::uint32_t material = mesh.mMaterialIndex < out.materials.size() ? mesh.mMaterialIndex : 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
      out.triangleMaterial.push_back(material);
    }
  }
  if (colourClamped) out.warnings.push_back(path.string() + ": colours outside 0..1 (or not numbers) were clamped");
  if (uvReplaced) out.warnings.push_back(path.string() + ": texture coordinates that were not numbers became (0, 0)");
  if (out.indices.empty())
    return makeError(path.string(), "", "the file has no faces (no triangles in any of its " + std::to_string(scene->mNumMeshes) +
                                            " meshes): a kite needs a surface");
  return out;
}

}  // namespace tako::assets
