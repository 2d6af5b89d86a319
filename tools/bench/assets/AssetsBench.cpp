// tako-bench-assets: importing a 100 000-triangle textured kite mesh (target: < 2 s,
// issue 8), end to end — assimp reading, plane and outline, bands, texture bake, glb
// export, the read-back check and the move into place.

#include "tako/assets/KiteImport.h"
#include "tako/assets/KiteMesh.h"

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using namespace tako;

// A 1.2 × 1.6 m sail as a 224 × 224 grid (100 352 triangles) with a gentle 1 cm wave
// across it (a real mesh is never exactly flat) and a 1024² painted texture.
assets::KiteMesh bigMesh() {
  assets::KiteMesh m;
  const int n = 224;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
      m.positionsM.emplace_back(1.2 * (u - 0.5), 1.6 * (v - 0.5), 0.01 * std::sin(6.0 * u) * std::sin(5.0 * v));
      m.normals.push_back(Vec3::UnitZ());
      m.uv.emplace_back(u, v);
      m.colours.push_back(Vec4::Ones());
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::uint32_t>(j * (n + 1) + i), row = static_cast<std::uint32_t>(n + 1);
      m.indices.insert(m.indices.end(), {a, a + 1, a + row + 1, a, a + row + 1, a + row});
    }
  m.texture = assets::Image::solid(1024, 1024, Vec4(0.96, 0.93, 0.85, 1.0));
  for (int y = 0; y < 1024; ++y)
    for (int x = 0; x < 1024; ++x)
      if (((x / 64) + (y / 64)) % 2 == 0) {
        std::uint8_t* p = m.texture.rgba.data() + (static_cast<std::size_t>(y) * 1024 + static_cast<std::size_t>(x)) * 4;
        p[0] = 204, p[1] = 41, p[2] = 26;
      }
  return m;
}

const fs::path& workDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("tako-bench-assets-" + std::to_string(::getpid()));
    fs::create_directories(d / "kites");
    if (auto s = assets::writeKiteGlb(bigMesh(), d / "big.glb"); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.error().describe().c_str());
      std::exit(1);
    }
    return d;
  }();
  return dir;
}

void BM_Import100kTriangleTexturedGlb(benchmark::State& state) {
  assets::ImportOptions o;
  o.name = "big";
  o.kitesDir = workDir() / "kites";
  o.overwrite = true;
  for (auto _ : state) {
    auto rep = assets::importKite(workDir() / "big.glb", o);
    if (!rep.ok()) {
      state.SkipWithError(rep.error().describe().c_str());
      break;
    }
    benchmark::DoNotOptimize(rep->def.pitchSet.size());
  }
  state.counters["triangles"] = 100352;
}
BENCHMARK(BM_Import100kTriangleTexturedGlb)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ReadKiteGlb100k(benchmark::State& state) {
  for (auto _ : state) {
    auto mesh = assets::readKiteGlb(workDir() / "big.glb");
    if (!mesh.ok()) {
      state.SkipWithError(mesh.error().describe().c_str());
      break;
    }
    benchmark::DoNotOptimize(mesh->triangleCount());
  }
}
BENCHMARK(BM_ReadKiteGlb100k)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  fs::remove_all(workDir(), ec);
  return 0;
}
