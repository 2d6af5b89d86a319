// FBX: assimp's own exporter converts a test-written OBJ to FBX (a format no test can
// reasonably write by hand); the importer must read it back to the same outline and
// painting. ASCII FBX, because Debian's assimp 5.2 cannot read its own binary FBX back
// ("FBX-Tokenize … block offset is out of range").

#include "MeshFiles.h"

#include "tako/assets/KiteImport.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <gtest/gtest.h>

#include <unistd.h>

namespace tako::assets {
namespace {

namespace fs = std::filesystem;

TEST(FbxImport, AnFbxWrittenByAssimpImportsToTheSameOutlineAndPainting) {
  const fs::path dir = fs::temp_directory_path() / ("tako-fbx-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "kites");
  test::writePng(dir / "paint.png", test::quadrantPicture(64));
  test::TestMesh m = test::quad(-0.4, -0.6, 0.4, 0.6);
  m.texture = "paint.png";
  test::writeObj(dir / "rect.obj", {m});
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile((dir / "rect.obj").string(), 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene, "fbxa", (dir / "rect.fbx").string()), AI_SUCCESS) << exporter.GetErrorString();

  ImportOptions o;
  o.name = "fbxrect";
  o.kitesDir = dir / "kites";
  auto rep = importKite(dir / "rect.fbx", o);
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  const aero::Outline out = aero::outlineOf(rep->def);
  // FBX stores single-precision floats: 1e-6 m.
  EXPECT_NEAR(out.widthM(), 0.8, 1e-6);
  EXPECT_NEAR(out.heightM(), 1.2, 1e-6);
  // The painting, sampled at the quadrants' centres (8-bit colour, doubled for filtering).
  const auto at = [&](double x, double y) { return rep->mesh.texture.sample((x + 0.4) / 0.8, (y + 0.6) / 1.2); };
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(at(-0.2, 0.3)[c], test::kRed[c], 2.0 / 255);
    EXPECT_NEAR(at(0.2, 0.3)[c], test::kIndigo[c], 2.0 / 255);
    EXPECT_NEAR(at(0.2, -0.3)[c], test::kBlack[c], 2.0 / 255);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tako::assets
