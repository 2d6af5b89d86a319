// The importer end to end: mesh files written by the test (OBJ + MTL + PNG, glTF with
// an external PNG) become kite folders whose outline, area and painting are the ones
// written; bad input gets a message naming the file and leaves nothing behind.

#include "MeshFiles.h"

#include "tako/assets/KiteImport.h"
#include "tako/assets/KiteMesh.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>

namespace tako::assets {
namespace {

namespace fs = std::filesystem;
using test::TestMesh;

class KiteImport : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::temp_directory_path() / ("tako-import-" + std::to_string(::getpid()) + "-" +
                                         std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(m_dir);
    fs::create_directories(m_dir / "kites");
  }
  void TearDown() override { fs::remove_all(m_dir); }
  ImportOptions options(const std::string& name) const {
    ImportOptions o;
    o.name = name;
    o.kitesDir = m_dir / "kites";
    return o;
  }
  // Every entry of the kites folder (temporary folders included).
  std::vector<std::string> kitesFolder() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(m_dir / "kites")) names.push_back(e.path().filename().string());
    return names;
  }
  fs::path m_dir;
};

// The mesh's extent in the sail plane (m, file frame).
std::pair<Vec2, Vec2> planeBox(const KiteMesh& mesh) {
  Vec2 lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const Vec3& p : mesh.positionsM) lo = lo.cwiseMin(p.head<2>()), hi = hi.cwiseMax(p.head<2>());
  return {lo, hi};
}

// The colour of the written texture at a sail point (m, kite file frame): the
// importer's texture is planar over the mesh's extent (checked against the uv).
Vec4 paintAt(const KiteMesh& mesh, const Vec2& p) {
  const auto [lo, hi] = planeBox(mesh);
  for (std::size_t i = 0; i < mesh.positionsM.size(); ++i) {
    const Vec2 expected = (mesh.positionsM[i].head<2>() - lo).cwiseQuotient(hi - lo);
    EXPECT_NEAR((mesh.uv[i] - expected).norm(), 0.0, 1e-5) << "vertex " << i;
  }
  const Vec2 uv = (p - lo).cwiseQuotient(hi - lo);
  return mesh.texture.sample(uv.x(), uv.y());
}

// 8-bit colour plus bilinear filtering away from edges: 1/255 per channel, doubled.
constexpr double kColourTol = 2.0 / 255.0;

void expectColour(const Vec4& got, const Vec4& want, const std::string& where) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], kColourTol) << where << " channel " << c;
}

TEST_F(KiteImport, ObjRoundTripKeepsOutlineAreaAndPainting) {
  // An 80 × 120 cm rectangle in centimetres (the unit is guessed), textured in quadrants.
  test::writePng(m_dir / "paint.png", test::quadrantPicture(64));
  TestMesh m = test::quad(-40, -60, 40, 60);
  m.texture = "paint.png";
  test::writeObj(m_dir / "rect.obj", {m});
  auto rep = importKite(m_dir / "rect.obj", options("objrect"));
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  EXPECT_DOUBLE_EQ(rep->metresPerUnit, 0.01);
  const aero::Outline o = aero::outlineOf(rep->def);
  // The box is cut exactly by the raster, so a rectangle comes back to round-off.
  EXPECT_NEAR(o.widthM(), 0.8, 1e-9);
  EXPECT_NEAR(o.heightM(), 1.2, 1e-9);
  ASSERT_EQ(rep->def.pitchSet.size(), 1u);
  EXPECT_TRUE(rep->def.rollSet.empty());  // = the pitch set
  EXPECT_NEAR(rep->def.pitchSet[0].sizeM.prod(), 0.96, 1e-9);

  // The folder as the engine reads it.
  auto def = aero::loadKiteFile(m_dir / "kites" / "objrect" / "kite.json");
  ASSERT_TRUE(def.ok()) << def.error().describe();
  auto mesh = readKiteGlb(m_dir / "kites" / "objrect" / "kite.glb");
  ASSERT_TRUE(mesh.ok()) << mesh.error().describe();
  EXPECT_EQ(mesh->triangleCount(), 2u);
  // OBJ's v runs up, so the picture's top half is the kite's top half.
  expectColour(paintAt(*mesh, Vec2(-0.2, 0.3)), test::kRed, "top left");
  expectColour(paintAt(*mesh, Vec2(0.2, 0.3)), test::kIndigo, "top right");
  expectColour(paintAt(*mesh, Vec2(-0.2, -0.3)), test::kPaper, "bottom left");
  expectColour(paintAt(*mesh, Vec2(0.2, -0.3)), test::kBlack, "bottom right");
  EXPECT_EQ(kitesFolder(), std::vector<std::string>{"objrect"});
}

// A 1 m diamond lying flat in a y-up glTF (normal +y, top toward −z), in two meshes:
// the left half textured, the right half a plain colour with vertex colours.
std::vector<TestMesh> flatDiamond(bool transform) {
  const Vec3 c(0, 0, 0), r(0.5, 0, 0), t(0, 0, -0.5), l(-0.5, 0, 0), b(0, 0, 0.5);
  // glTF's uv: u = x + ½, v = z + ½ (v runs down the picture).
  auto uvOf = [](const Vec3& p) { return Vec2(p.x() + 0.5, p.z() + 0.5); };
  TestMesh left, right;
  left.positions = {c, t, l, b};
  right.positions = {c, r, t, b};
  for (const Vec3& p : left.positions) left.uv.push_back(uvOf(p));
  for (const Vec3& p : right.positions) right.uv.push_back(uvOf(p));
  // Counter-clockwise seen from +y: centre → right → top → left → bottom.
  left.indices = {0, 1, 2, 0, 2, 3};
  right.indices = {0, 1, 2, 0, 3, 1};
  left.texture = "paint.png";
  left.textureTransformHalf = transform;
  right.baseColour = test::kIndigo;
  right.colours.assign(4, Vec4(1.0, 0.5, 0.25, 1.0));
  return {left, right};
}

TEST_F(KiteImport, GltfRoundTripFindsThePlaneMergesMeshesAndKeepsColours) {
  test::writePng(m_dir / "paint.png", test::quadrantPicture(64));
  test::writeGltf(m_dir / "diamond.gltf", flatDiamond(false));
  auto rep = importKite(m_dir / "diamond.gltf", options("flatdiamond"));
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  // The plane's normal is the file's +y (the winding faces it) and the top is −z.
  EXPECT_NEAR(rep->normalInFile.y(), 1.0, 1e-9);
  EXPECT_NEAR(rep->upInFile.z(), -1.0, 1e-9);
  EXPECT_DOUBLE_EQ(rep->metresPerUnit, 1.0);
  // The outline: the written mesh spans the 1 × 1 m diamond, centred.
  const auto [lo, hi] = planeBox(rep->mesh);
  EXPECT_NEAR(lo.x(), -0.5, 1e-6);
  EXPECT_NEAR(hi.y(), 0.5, 1e-6);
  EXPECT_NEAR((hi - lo).x(), 1.0, 1e-6);
  EXPECT_NEAR((hi - lo).y(), 1.0, 1e-6);
  // Area: the bands keep the raster's area; a 256-cell raster of the diamond adds or
  // misses at most half a cell (1/512 m) along its 2√2 m perimeter: 0.0055 m².
  double area = 0;
  for (const auto& r : rep->def.pitchSet) area += r.sizeM.prod();
  EXPECT_NEAR(area, 0.5, 0.5 / 256 * 2.0 * std::sqrt(2.0));
  EXPECT_NEAR(rep->meshAreaM2, 0.5, 1e-6);

  auto def = aero::loadKiteFile(m_dir / "kites" / "flatdiamond" / "kite.json");
  ASSERT_TRUE(def.ok()) << def.error().describe();
  auto mesh = readKiteGlb(m_dir / "kites" / "flatdiamond" / "kite.glb");
  ASSERT_TRUE(mesh.ok()) << mesh.error().describe();
  EXPECT_EQ(mesh->triangleCount(), 4u);
  // Left half: the picture as mapped (glTF's v down: the picture's top is the kite's top).
  expectColour(paintAt(*mesh, Vec2(-0.2, 0.1)), test::kRed, "left, upper");
  expectColour(paintAt(*mesh, Vec2(-0.1, -0.2)), test::kPaper, "left, lower");
  // Right half: its base colour, and its vertex colours kept on its vertices.
  expectColour(paintAt(*mesh, Vec2(0.2, 0.05)), test::kIndigo, "right");
  int coloured = 0;
  for (std::size_t i = 0; i < mesh->positionsM.size(); ++i)
    if (mesh->positionsM[i].x() > 0.25) {
      EXPECT_NEAR(mesh->colours[i].y(), 0.5, 1e-3);
      ++coloured;
    }
  EXPECT_GE(coloured, 1);
}

TEST_F(KiteImport, GltfTextureTransformComesThrough) {
  // KHR_texture_transform scale ½ maps the left half onto the picture's top-left
  // quadrant only, so all of it is red (without the transform its lower part is paper).
  test::writePng(m_dir / "paint.png", test::quadrantPicture(64));
  test::writeGltf(m_dir / "diamond.gltf", flatDiamond(true));
  auto rep = importKite(m_dir / "diamond.gltf", options("transformed"));
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  auto def = aero::loadKiteFile(m_dir / "kites" / "transformed" / "kite.json");
  auto mesh = readKiteGlb(m_dir / "kites" / "transformed" / "kite.glb");
  ASSERT_TRUE(def.ok() && mesh.ok());
  expectColour(paintAt(*mesh, Vec2(-0.2, 0.1)), test::kRed, "left, upper");
  expectColour(paintAt(*mesh, Vec2(-0.1, -0.2)), test::kRed, "left, lower");
}

TEST_F(KiteImport, KiteMeshLoadsInTheBodyFrame) {
  test::writeObj(m_dir / "rect.obj", {test::quad(-0.4, -0.6, 0.4, 0.6)});
  auto rep = importKite(m_dir / "rect.obj", options("body"));
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  const aero::KiteMassProperties mass = aero::computeMassProperties(rep->def);
  auto mesh = loadKiteMesh(m_dir / "kites" / "body" / "kite.glb", rep->def);
  ASSERT_TRUE(mesh.ok()) << mesh.error().describe();
  Vec3 lo = Vec3::Constant(1e9), hi = -lo;
  for (const Vec3& p : mesh->positionsM) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // The file frame's origin is the outline's centre; the body frame's is the CG.
  EXPECT_NEAR(lo.x(), -0.4 - mass.cgM.x(), 1e-6);
  EXPECT_NEAR(hi.y(), 0.6 - mass.cgM.y(), 1e-6);
  EXPECT_NEAR(lo.z(), -mass.cgM.z(), 1e-6);
  // No texture in the file: the material's colour (OBJ's default white) fills it.
  expectColour(mesh->texture.sample(0.5, 0.5), Vec4::Ones(), "untextured");
}

TEST_F(KiteImport, HandWrittenRectanglesOverrideTheAutoOnes) {
  test::writeObj(m_dir / "rect.obj", {test::quad(-0.4, -0.6, 0.4, 0.6)});
  std::ofstream(m_dir / "rects.json") << R"({"pitch_set": [
      {"center_m": [-0.2, 0.0], "size_m": [0.4, 1.2], "cells": [1, 3]},
      {"center_m": [0.2, 0.0], "size_m": [0.4, 1.2], "cells": [1, 3]}],
    "bridle_m": [0.0, 0.2, 0.0]})";
  ImportOptions o = options("hand");
  o.rectanglesFile = m_dir / "rects.json";
  auto rep = importKite(m_dir / "rect.obj", o);
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  ASSERT_EQ(rep->def.pitchSet.size(), 2u);
  EXPECT_DOUBLE_EQ(rep->def.bridleM.y(), 0.2);
  EXPECT_EQ(rep->outline.pitchSet.size(), 1u);  // the auto decomposition, still reported

  // A wrong field in the hand-written file is named with that file.
  std::ofstream(m_dir / "bad.json") << R"({"pitch_set": [{"center_m": [0, 0], "size_m": [0.8, -1]}]})";
  o.name = "hand2";
  o.rectanglesFile = m_dir / "bad.json";
  auto bad = importKite(m_dir / "rect.obj", o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().file.find("bad.json"), std::string::npos) << bad.error().describe();
  EXPECT_EQ(bad.error().field, "pitch_set[0].size_m[1]") << bad.error().describe();
}

// ---- bad input ----

TEST_F(KiteImport, RefusesFilesAssimpCannotReadOrWithoutFaces) {
  auto missing = importKite(m_dir / "nothing.glb", options("a"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().describe().find("nothing.glb"), std::string::npos);

  std::ofstream(m_dir / "garbage.glb") << "this is not a mesh";
  auto garbage = importKite(m_dir / "garbage.glb", options("a"));
  ASSERT_FALSE(garbage.ok());
  EXPECT_NE(garbage.error().describe().find("garbage.glb"), std::string::npos) << garbage.error().describe();

  std::ofstream(m_dir / "points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n";
  auto points = importKite(m_dir / "points.obj", options("a"));
  ASSERT_FALSE(points.ok());
  EXPECT_NE(points.error().describe().find("points.obj"), std::string::npos) << points.error().describe();
  EXPECT_NE(points.error().message.find("no faces"), std::string::npos) << points.error().describe();
  EXPECT_TRUE(kitesFolder().empty());
}

TEST_F(KiteImport, WarnsOnASlightlyBentSailAndRefusesABox) {
  // A sail bowed by 6 cm over 1.2 m (a pyramid): its vertices leave the best plane
  // (through the surface's centroid, 2 cm up) by 4 cm, 3.3 % of its side, above the 2 % warning.
  TestMesh bent = test::quad(-0.4, -0.6, 0.4, 0.6);
  bent.positions.push_back(Vec3(0, 0, 0.06));
  bent.uv.push_back(Vec2(0.5, 0.5));
  bent.indices = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  test::writeObj(m_dir / "bent.obj", {bent});
  auto rep = importKite(m_dir / "bent.obj", options("bent"));
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  ASSERT_FALSE(rep->warnings.empty());
  EXPECT_NE(rep->warnings[0].find("mm"), std::string::npos) << rep->warnings[0];
  EXPECT_NEAR(rep->maxDepthM, 0.04, 0.005);

  // A 1 m cube: every side is as far from the "plane" as its size.
  TestMesh cube;
  for (int i = 0; i < 8; ++i) cube.positions.push_back(Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1)), cube.uv.push_back(Vec2(0, 0));
  cube.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  test::writeObj(m_dir / "cube.obj", {cube});
  auto box = importKite(m_dir / "cube.obj", options("cube"));
  ASSERT_FALSE(box.ok());
  EXPECT_EQ(box.error().field, "planarity") << box.error().describe();
  EXPECT_NE(box.error().describe().find("cube.obj"), std::string::npos);
  EXPECT_EQ(kitesFolder(), std::vector<std::string>{"bent"});
}

TEST_F(KiteImport, MissingOrCorruptTextureFallsBackToTheColourWithAWarning) {
  std::ofstream(m_dir / "corrupt.png") << "not a png at all";
  for (const char* texture : {"absent.png", "corrupt.png"}) {
    TestMesh m = test::quad(-0.4, -0.6, 0.4, 0.6);
    m.texture = texture;
    m.baseColour = test::kRed;
    test::writeObj(m_dir / "k.obj", {m});
    ImportOptions o = options(texture[0] == 'a' ? "kabsent" : "kcorrupt");
    auto rep = importKite(m_dir / "k.obj", o);
    ASSERT_TRUE(rep.ok()) << rep.error().describe();
    ASSERT_FALSE(rep->warnings.empty()) << texture;
    EXPECT_NE(rep->warnings[0].find(texture), std::string::npos) << rep->warnings[0];
    expectColour(rep->mesh.texture.sample(0.5, 0.5), test::kRed, texture);
  }
}

TEST_F(KiteImport, RefusesAbsurdSizesAndNamesOutsideTheKitesFolder) {
  test::writeObj(m_dir / "huge.obj", {test::quad(-4e5, -6e5, 4e5, 6e5)});
  auto huge = importKite(m_dir / "huge.obj", options("huge"));
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.error().field, "size") << huge.error().describe();

  test::writeObj(m_dir / "ok.obj", {test::quad(-0.4, -0.6, 0.4, 0.6)});
  ImportOptions tiny = options("tiny");
  tiny.metresPerUnit = 1e-4;
  auto small = importKite(m_dir / "ok.obj", tiny);
  ASSERT_FALSE(small.ok());
  EXPECT_EQ(small.error().field, "size") << small.error().describe();

  for (const char* name : {"../escape", "a/b", ".hidden", "", "x y"}) {
    ImportOptions o = options(name);
    if (std::string(name).empty()) o.name = "/";
    auto r = importKite(m_dir / "ok.obj", o);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_EQ(r.error().field, "--name") << r.error().describe();
  }
  // A shipped kite's name would be shadowed by the folder: refused.
  std::ofstream(m_dir / "kites" / "rectangle.json") << "{}";
  auto shadow = importKite(m_dir / "ok.obj", options("rectangle"));
  ASSERT_FALSE(shadow.ok());
  EXPECT_EQ(kitesFolder(), std::vector<std::string>{"rectangle.json"});
  EXPECT_FALSE(fs::exists(m_dir / "escape"));
}

TEST_F(KiteImport, AnExistingKiteIsReplacedOnlyWhenAsked) {
  test::writeObj(m_dir / "ok.obj", {test::quad(-0.4, -0.6, 0.4, 0.6)});
  ASSERT_TRUE(importKite(m_dir / "ok.obj", options("twice")).ok());
  auto again = importKite(m_dir / "ok.obj", options("twice"));
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("--force"), std::string::npos);
  ImportOptions o = options("twice");
  o.overwrite = true;
  o.arealDensityKgM2 = 0.3;
  auto forced = importKite(m_dir / "ok.obj", o);
  ASSERT_TRUE(forced.ok()) << forced.error().describe();
  auto def = aero::loadKiteFile(m_dir / "kites" / "twice" / "kite.json");
  ASSERT_TRUE(def.ok());
  EXPECT_DOUBLE_EQ(def->arealDensityKgM2, 0.3);
  EXPECT_EQ(kitesFolder(), std::vector<std::string>{"twice"});
}

}  // namespace
}  // namespace tako::assets

namespace tako::assets {
namespace {

TEST_F(KiteImport, TheShippedYakkoMeshImportsAsItsBodyAndSleeves) {
  // kitegen's yakko.glb, through the whole importer: the auto rectangles must be the
  // shipped yakko's hand-made ones (docs/kite-format.md) to a raster cell (1/256 m).
  auto rep = importKite(std::filesystem::path(TAKO_SOURCE_DIR) / "content" / "kites" / "yakko.glb", options("yakko2"));
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  auto shipped = aero::loadKiteFile(std::filesystem::path(TAKO_SOURCE_DIR) / "content" / "kites" / "yakko.json");
  ASSERT_TRUE(shipped.ok());
  ASSERT_EQ(rep->def.pitchSet.size(), shipped->pitchSet.size());
  ASSERT_EQ(rep->def.rollSet.size(), shipped->rollSet.size());
  const double cell = 1.0 / 256;
  for (std::size_t i = 0; i < shipped->pitchSet.size(); ++i) {
    EXPECT_NEAR((rep->def.pitchSet[i].centerM - shipped->pitchSet[i].centerM).norm(), 0.0, cell) << i;
    EXPECT_NEAR((rep->def.pitchSet[i].sizeM - shipped->pitchSet[i].sizeM).norm(), 0.0, 2 * cell) << i;
  }
  // The shipped roll set lists the sleeve band first; the importer goes bottom to top.
  EXPECT_NEAR((rep->def.rollSet[1].sizeM - shipped->rollSet[0].sizeM).norm(), 0.0, 2 * cell);
  EXPECT_NEAR((rep->def.rollSet[0].sizeM - shipped->rollSet[1].sizeM).norm(), 0.0, 2 * cell);
  // Its painting survives: the texture is re-baked but the same colour sits at the face.
  auto original = readKiteGlb(std::filesystem::path(TAKO_SOURCE_DIR) / "content" / "kites" / "yakko.glb");
  ASSERT_TRUE(original.ok());
  for (const Vec2& p : {Vec2(0.0, 0.24), Vec2(0.0, -0.17), Vec2(-0.35, 0.25), Vec2(0.0, 0.0)}) {
    const Vec2 uv = (p - Vec2(-0.5, -0.4)).cwiseQuotient(Vec2(1.0, 0.8));
    const Vec4 a = original->texture.sample(uv.x(), uv.y()), b = rep->mesh.texture.sample(uv.x(), uv.y());
    // Re-sampling a 640 px painting onto 640 px: a few 8-bit steps at most away from edges.
    EXPECT_NEAR((a - b).head<3>().norm(), 0.0, 0.05) << p.transpose();
  }
}

}  // namespace
}  // namespace tako::assets

namespace tako::assets {
namespace {

TEST_F(KiteImport, TheShippedRectangleMeshImportsToTheShippedRectangle) {
  // kitegen's rectangle.glb (a 1800-triangle grid, single-precision floats) through the
  // whole importer gives back rectangle.json's aero fields: the same rectangle, bridle,
  // spars and tails (to the micrometre grid the importer writes on).
  auto rep = importKite(std::filesystem::path(TAKO_SOURCE_DIR) / "content" / "kites" / "rectangle.glb", options("rect2"));
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  auto shipped = aero::loadKiteFile(std::filesystem::path(TAKO_SOURCE_DIR) / "content" / "kites" / "rectangle.json");
  ASSERT_TRUE(shipped.ok());
  const aero::KiteDef& a = rep->def;
  const aero::KiteDef& b = *shipped;
  ASSERT_EQ(a.pitchSet.size(), 1u);
  EXPECT_NEAR((a.pitchSet[0].sizeM - b.pitchSet[0].sizeM).norm(), 0.0, 1e-9);
  EXPECT_NEAR((a.pitchSet[0].centerM - b.pitchSet[0].centerM).norm(), 0.0, 1e-9);
  EXPECT_EQ(a.pitchSet[0].cellsX, b.pitchSet[0].cellsX);
  EXPECT_EQ(a.pitchSet[0].cellsY, b.pitchSet[0].cellsY);
  EXPECT_TRUE(a.rollSet.empty());
  EXPECT_NEAR((a.bridleM - b.bridleM).norm(), 0.0, 1e-9);
  ASSERT_EQ(a.frame.spars.size(), b.frame.spars.size());
  for (std::size_t i = 0; i < a.frame.spars.size(); ++i) {
    EXPECT_NEAR((a.frame.spars[i].fromM - b.frame.spars[i].fromM).norm(), 0.0, 1e-9) << i;
    EXPECT_NEAR((a.frame.spars[i].toM - b.frame.spars[i].toM).norm(), 0.0, 1e-9) << i;
  }
  EXPECT_EQ(a.frame.bowSpar, b.frame.bowSpar);
  ASSERT_EQ(a.tails.size(), b.tails.size());
  for (std::size_t i = 0; i < a.tails.size(); ++i) EXPECT_NEAR((a.tails[i].attachM - b.tails[i].attachM).norm(), 0.0, 1e-9) << i;
  EXPECT_DOUBLE_EQ(a.arealDensityKgM2, b.arealDensityKgM2);
  EXPECT_DOUBLE_EQ(effectiveAspectRatio(a), effectiveAspectRatio(b));
}

}  // namespace
}  // namespace tako::assets
