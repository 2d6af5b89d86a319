// tako-kitegen: paints the shipped kites and writes their meshes, so that the assets
// in content/kites/ can be re-made (docs/import.md).
//   tako-kitegen [--out DIR] [--preview DIR]
// Writes DIR/NAME.glb (default content/kites/) for rectangle, diamond and yakko, in
// the frame of content/kites/NAME.json, and checks each against that file's outline.
// --preview also writes each painting as NAME.png.

#include "Painting.h"

#include "tako/aero/KiteDef.h"
#include "tako/assets/KiteMesh.h"
#include "tako/core/Paths.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

using tako::Vec2;
using tako::Vec3;
using tako::Vec4;

// 640 px per metre: 0.8 × 1.2 m → 512 × 768 px; the brush strokes are ≥ 6 px wide.
constexpr double kPxPerM = 640.0;
// 3 × 3 samples per pixel: smooth sumi edges without blurring them.
constexpr int kSamples = 3;
// Mesh cells of ~4 cm, so that the frame's bow bends the sail smoothly.
constexpr int kCellsPerM = 25;

tako::assets::Image paint(const tako::kitegen::Painting& k) {
  const Vec2 ext = k.maxM - k.minM;
  tako::assets::Image img;
  img.width = static_cast<int>(std::lround(ext.x() * kPxPerM));
  img.height = static_cast<int>(std::lround(ext.y() * kPxPerM));
  img.rgba.assign(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4, 0);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      Vec4 sum = Vec4::Zero();
      int in = 0;
      for (int sy = 0; sy < kSamples; ++sy)
        for (int sx = 0; sx < kSamples; ++sx) {
          const Vec2 p = k.minM + Vec2((x + (sx + 0.5) / kSamples) / kPxPerM, (y + (sy + 0.5) / kSamples) / kPxPerM);
          if (!k.inside(p)) continue;
          sum += k.colour(p);
          ++in;
        }
      // Outside the outline: the nearest colour would need a search; paper at alpha 0 is
      // what the importer's edge fill converges to on these paper-bordered kites.
      Vec4 c = in > 0 ? Vec4(sum / in) : Vec4(0.07, 0.06, 0.06, 0.0);
      if (in > 0) c.w() = static_cast<double>(in) / (kSamples * kSamples);
      std::uint8_t* px = img.rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 4;
      for (int ch = 0; ch < 4; ++ch) px[ch] = static_cast<std::uint8_t>(std::lround(std::clamp(c[ch], 0.0, 1.0) * 255.0));
    }
  return img;
}

tako::assets::KiteMesh meshOf(const tako::kitegen::Painting& k) {
  tako::assets::KiteMesh m;
  const Vec2 ext = k.maxM - k.minM;
  for (const auto& q : k.patches) {
    // A bilinear grid over each convex patch (exact for rectangles and the rhombus).
    const double side = std::max((q[1] - q[0]).norm(), (q[3] - q[0]).norm());
    const int n = std::max(2, static_cast<int>(std::ceil(side * kCellsPerM)));
    const auto base = static_cast<std::uint32_t>(m.positionsM.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
        const Vec2 p = (1 - u) * (1 - v) * q[0] + u * (1 - v) * q[1] + u * v * q[2] + (1 - u) * v * q[3];
        m.positionsM.emplace_back(p.x(), p.y(), 0.0);
        m.normals.push_back(Vec3::UnitZ());
        m.uv.push_back((p - k.minM).cwiseQuotient(ext));
        m.colours.push_back(Vec4::Ones());
      }
    const auto row = static_cast<std::uint32_t>(n + 1);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::uint32_t a = base + static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
        m.indices.insert(m.indices.end(), {a, a + 1, a + row + 1, a, a + row + 1, a + row});
      }
  }
  m.texture = paint(k);
  return m;
}

int usage(const char* message) {
  if (message != nullptr) std::fprintf(stderr, "tako kitegen: %s\n", message);
  std::fprintf(stderr, "usage: tako-kitegen [--out DIR] [--preview DIR]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = tako::paths::contentPath("kites"), preview;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--out" && i + 1 < argc) out = argv[++i];
    else if (arg == "--preview" && i + 1 < argc) preview = argv[++i];
    else return usage(("unknown argument " + arg).c_str());
  }
  int failures = 0;
  for (const auto& k : tako::kitegen::traditionalKites()) {
    // The mesh must sit in the frame of the kite file it will fly with.
    auto def = tako::aero::loadKiteFile(tako::paths::contentPath("kites/" + k.name + ".json"));
    if (!def.ok()) {
      std::fprintf(stderr, "tako kitegen: %s\n", def.error().describe().c_str());
      ++failures;
      continue;
    }
    const tako::aero::Outline o = tako::aero::outlineOf(*def);
    if ((o.minM - k.minM).minCoeff() < -1e-9 || (o.maxM - k.maxM).maxCoeff() > 1e-9) {
      std::fprintf(stderr, "tako kitegen: %s: the painting's outline does not contain the kite file's rectangles\n", k.name.c_str());
      ++failures;
      continue;
    }
    const tako::assets::KiteMesh mesh = meshOf(k);
    const auto path = out / (k.name + ".glb");
    if (auto s = tako::assets::writeKiteGlb(mesh, path); !s.ok()) {
      std::fprintf(stderr, "tako kitegen: %s\n", s.error().describe().c_str());
      ++failures;
      continue;
    }
    std::printf("wrote %s: %zu triangles, %d × %d px painting\n", path.string().c_str(), mesh.triangleCount(), mesh.texture.width,
                mesh.texture.height);
    if (!preview.empty()) {
      std::filesystem::create_directories(preview);
      auto png = tako::assets::encodePng(mesh.texture);
      if (png.ok()) std::ofstream(preview / (k.name + ".png"), std::ios::binary).write(reinterpret_cast<const char*>(png->data()), static_cast<std::streamsize>(png->size()));
    }
  }
  return failures == 0 ? 0 : 1;
}
