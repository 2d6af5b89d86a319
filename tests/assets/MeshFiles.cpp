#include "MeshFiles.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <sstream>

namespace tako::assets::test {

const Vec4 kRed(0.8, 0.1, 0.1, 1.0), kIndigo(0.15, 0.2, 0.45, 1.0), kPaper(0.95, 0.92, 0.85, 1.0), kBlack(0.05, 0.05, 0.05, 1.0);

Image quadrantPicture(int n) {
  Image img = Image::solid(n, n, kPaper);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      // Rows are bottom first: y ≥ n/2 is the top half.
      const bool top = y >= n / 2, left = x < n / 2;
      const Vec4 c = top ? (left ? kRed : kIndigo) : (left ? kPaper : kBlack);
      for (int ch = 0; ch < 4; ++ch)
        img.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(n) + static_cast<std::size_t>(x)) * 4 + static_cast<std::size_t>(ch)] =
            static_cast<std::uint8_t>(std::lround(c[ch] * 255.0));
    }
  return img;
}

std::filesystem::path writePng(const std::filesystem::path& path, const Image& image) {
  auto png = encodePng(image);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(png->data()), static_cast<std::streamsize>(png->size()));
  return path;
}

TestMesh quad(double x0, double y0, double x1, double y1, double z) {
  TestMesh m;
  m.positions = {Vec3(x0, y0, z), Vec3(x1, y0, z), Vec3(x1, y1, z), Vec3(x0, y1, z)};
  m.uv = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

void writeObj(const std::filesystem::path& objPath, const std::vector<TestMesh>& meshes) {
  const auto mtl = std::filesystem::path(objPath).replace_extension(".mtl");
  std::ofstream m(mtl);
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const Vec4& c = meshes[i].baseColour;
    m << "newmtl m" << i << "\nKd " << c.x() << " " << c.y() << " " << c.z() << "\n";
    if (!meshes[i].texture.empty()) m << "map_Kd " << meshes[i].texture << "\n";
  }
  std::ofstream o(objPath);
  o << "mtllib " << mtl.filename().string() << "\n";
  std::size_t base = 1;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const TestMesh& t = meshes[i];
    o << "o part" << i << "\nusemtl m" << i << "\n";
    for (std::size_t v = 0; v < t.positions.size(); ++v) {
      o << "v " << t.positions[v].x() << " " << t.positions[v].y() << " " << t.positions[v].z();
      if (!t.colours.empty()) o << " " << t.colours[v].x() << " " << t.colours[v].y() << " " << t.colours[v].z();
      o << "\n";
    }
    for (const Vec2& uv : t.uv) o << "vt " << uv.x() << " " << uv.y() << "\n";
    for (std::size_t f = 0; f + 2 < t.indices.size(); f += 3) {
      o << "f";
      for (int k = 0; k < 3; ++k) o << " " << base + t.indices[f + static_cast<std::size_t>(k)] << "/" << base + t.indices[f + static_cast<std::size_t>(k)];
      o << "\n";
    }
    base += t.positions.size();
  }
}

namespace {

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0, b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t n = (b0 << 16) | (b1 << 8) | b2;
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[n & 63] : '=';
  }
  return out;
}

// "m0", "m1", … (through a stream: GCC 12 warns falsely on short string concatenation).
std::string nameOf(std::size_t i) {
  std::ostringstream s;
  s << "m" << i;
  return s.str();
}

template <class T>
std::size_t append(std::vector<std::uint8_t>& buf, const T& value) {
  const std::size_t at = buf.size();
  buf.resize(at + sizeof(T));
  std::memcpy(buf.data() + at, &value, sizeof(T));
  return at;
}

}  // namespace

void writeGltf(const std::filesystem::path& gltfPath, const std::vector<TestMesh>& meshes) {
  using nlohmann::json;
  json doc = {{"asset", {{"version", "2.0"}}}, {"scene", 0}};
  std::vector<std::uint8_t> buf;
  json nodes = json::array(), gmeshes = json::array(), accessors = json::array(), views = json::array(), materials = json::array(),
       textures = json::array(), images = json::array();
  bool transform = false;
  auto view = [&](std::size_t offset, std::size_t length, int target) {
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}, {"target", target}});
    return views.size() - 1;
  };
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const TestMesh& t = meshes[i];
    json attributes;
    // Positions, with the bounds glTF requires.
    std::size_t at = buf.size();
    Vec3 lo = Vec3::Constant(1e30), hi = -lo;
    for (const Vec3& p : t.positions) {
      for (int k = 0; k < 3; ++k) append(buf, static_cast<float>(p[k]));
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
    accessors.push_back({{"bufferView", view(at, buf.size() - at, 34962)}, {"componentType", 5126}, {"count", t.positions.size()},
                         {"type", "VEC3"}, {"min", {static_cast<float>(lo.x()), static_cast<float>(lo.y()), static_cast<float>(lo.z())}},
                         {"max", {static_cast<float>(hi.x()), static_cast<float>(hi.y()), static_cast<float>(hi.z())}}});
    attributes["POSITION"] = accessors.size() - 1;
    at = buf.size();
    for (const Vec2& uv : t.uv) append(buf, static_cast<float>(uv.x())), append(buf, static_cast<float>(uv.y()));
    accessors.push_back({{"bufferView", view(at, buf.size() - at, 34962)}, {"componentType", 5126}, {"count", t.uv.size()}, {"type", "VEC2"}});
    attributes["TEXCOORD_0"] = accessors.size() - 1;
    if (!t.colours.empty()) {
      at = buf.size();
      for (const Vec4& c : t.colours)
        for (int k = 0; k < 4; ++k) append(buf, static_cast<float>(c[k]));
      accessors.push_back({{"bufferView", view(at, buf.size() - at, 34962)}, {"componentType", 5126}, {"count", t.colours.size()}, {"type", "VEC4"}});
      attributes["COLOR_0"] = accessors.size() - 1;
    }
    at = buf.size();
    for (std::uint32_t idx : t.indices) append(buf, idx);
    accessors.push_back({{"bufferView", view(at, buf.size() - at, 34963)}, {"componentType", 5125}, {"count", t.indices.size()}, {"type", "SCALAR"}});
    const std::size_t indexAccessor = accessors.size() - 1;
    json pbr = {{"baseColorFactor", {t.baseColour.x(), t.baseColour.y(), t.baseColour.z(), t.baseColour.w()}}, {"metallicFactor", 0.0}};
    if (!t.texture.empty()) {
      images.push_back({{"uri", t.texture}});
      textures.push_back({{"source", images.size() - 1}});
      json info = {{"index", textures.size() - 1}};
      if (t.textureTransformHalf) {
        info["extensions"] = {{"KHR_texture_transform", {{"offset", {0.0, 0.0}}, {"scale", {0.5, 0.5}}}}};
        transform = true;
      }
      pbr["baseColorTexture"] = info;
    }
    materials.push_back({{"name", nameOf(i)}, {"pbrMetallicRoughness", pbr}});
    gmeshes.push_back({{"primitives", {{{"attributes", attributes}, {"indices", indexAccessor}, {"material", i}}}}});
    nodes.push_back({{"mesh", i}});
  }
  json sceneNodes = json::array();
  for (std::size_t i = 0; i < nodes.size(); ++i) sceneNodes.push_back(i);
  doc["scenes"] = {{{"nodes", sceneNodes}}};
  doc["nodes"] = nodes;
  doc["meshes"] = gmeshes;
  doc["accessors"] = accessors;
  doc["bufferViews"] = views;
  doc["materials"] = materials;
  if (!textures.empty()) doc["textures"] = textures, doc["images"] = images;
  if (transform) doc["extensionsUsed"] = {"KHR_texture_transform"};
  doc["buffers"] = {{{"byteLength", buf.size()}, {"uri", "data:application/octet-stream;base64," + base64(buf)}}};
  std::ofstream(gltfPath) << doc.dump(1);
}

}  // namespace tako::assets::test
