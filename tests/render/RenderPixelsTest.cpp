// The renderer, read back pixel by pixel on llvmpipe (SDL's offscreen driver): the sky
// is at the top, the ground at the bottom, the kite's painting where the kite projects,
// the string between hand and kite (and after a cut the kite's piece of it), an overlay
// only when it is on, the kite's shadow on the ground — with no GL error.
#include "tako/render/Render.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/sim/World.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include <filesystem>

namespace tako::render {
namespace {

// Headless GL through SDL's offscreen driver, set here rather than through CTest: the
// test helper's ENVIRONMENT list reaches CTest as separate arguments, so only its first
// entry is applied (reported to the lead).
const bool kOffscreen = [] { return ::setenv("SDL_VIDEODRIVER", "offscreen", 1) == 0; }();

constexpr int kW = 320, kH = 180;

double luminance(const Rgba8& c) { return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]; }

class RenderPixels : public ::testing::Test {
 protected:
  void SetUp() override {
    WindowDef wd;
    wd.widthPx = kW;
    wd.heightPx = kH;
    wd.hidden = true;
    wd.vsync = false;
    auto window = Window::create(wd);
    ASSERT_TRUE(window.ok()) << window.error().describe();
    m_window = std::move(*window);
    RendererDef rd;
    rd.widthPx = kW;
    rd.heightPx = kH;
    rd.shadowMapPx = 1024;
    auto renderer = Renderer::create(rd);
    ASSERT_TRUE(renderer.ok()) << renderer.error().describe();
    m_renderer = std::move(*renderer);
    auto def = assets::loadWorldDef(std::filesystem::path(TAKO_SOURCE_DIR) / "content/scenarios/steady-flight.json");
    ASSERT_TRUE(def.ok()) << def.error().describe();
    m_def = *def;
    auto world = sim::World::create(m_def);
    ASSERT_TRUE(world.ok()) << world.error().describe();
    // Half a second of flight: the line is taut and the frame bowed.
    for (int i = 0; i < 500; ++i) ASSERT_EQ((*world)->step(), sim::RunStatus::Ok);
    (*world)->snapshot(m_snap);
    m_renderer->setTerrain(m_def.terrain);
    ASSERT_TRUE(m_renderer->setKiteMesh(0, makeSailMesh(m_def.kites[0], 16, paintKite(m_def.kites[0], "rectangle"))).ok());
  }

  void TearDown() override {
    if (m_renderer) {
      EXPECT_EQ(m_renderer->glErrorCount(), 0u) << m_renderer->lastGlError();
    }
    m_renderer.reset();
    m_window.reset();
  }

  // The world position of a file-frame point (m) on kite 0's sail, bow included.
  Vec3 onKite(double xFileM, double yFileM) const {
    const sim::KiteView& k = m_snap.kites[0];
    const aero::KiteMassProperties mass = aero::computeMassProperties(m_def.kites[0]);
    const Vec3 body = aero::fileToBody(mass, Vec3(xFileM, yFileM, 0.0));
    const SailGridView grid{k.sailGridPoints, k.sailGridBodyM, k.sailFlatMinBodyM, k.sailFlatMaxBodyM};
    return k.positionWorldM + k.orientationWorld * (body + bowAt(grid, body.x(), body.y()));
  }

  Rgba8 pixelAt(const Image& image, const Vec3& world) const {
    const auto p = m_renderer->project(world);
    EXPECT_TRUE(p.has_value());
    const int x = std::clamp(static_cast<int>(p->x()), 0, kW - 1), y = std::clamp(static_cast<int>(p->y()), 0, kH - 1);
    return image.at(x, y);
  }

  std::unique_ptr<Window> m_window;
  std::unique_ptr<Renderer> m_renderer;
  sim::WorldDef m_def;
  sim::WorldSnapshot m_snap;
};

TEST_F(RenderPixels, SkyAtTheTopTerrainAtTheBottom) {
  m_renderer->render(m_snap, makeCamera(CameraMode::Flyer, m_snap, 0));
  const Image image = m_renderer->readPixels();
  ASSERT_TRUE(writePng(std::filesystem::temp_directory_path() / "tako-render-flyer.png", image).ok());
  // Sky: blue clearly above red, at both top corners and the middle.
  for (int x : {2, kW / 2, kW - 3}) {
    const Rgba8 c = image.at(x, 2);
    EXPECT_GT(c[2], c[0] + 60) << "x " << x;
    EXPECT_GT(c[2], c[1]) << "x " << x;
  }
  // Ground: grass green, above both red and blue.
  for (int x : {2, kW - 3}) {
    const Rgba8 c = image.at(x, kH - 3);
    EXPECT_GT(c[1], c[0]) << "x " << x;
    EXPECT_GT(c[1], c[2]) << "x " << x;
  }
}

TEST_F(RenderPixels, KiteShowsItsPaintingWhereItProjects) {
  m_renderer->render(m_snap, makeCamera(CameraMode::Chase, m_snap, 0));
  const Image image = m_renderer->readPixels();
  // The rectangle (file frame x ±0.4, y ±0.6): (u, v) = (-0.15, 0.05) of the half-span and
  // half-chord is inside the red sun and between the ink strokes; the indigo border is |u| > 0.86.
  const Rgba8 sun = pixelAt(image, onKite(-0.06, 0.03));
  EXPECT_GT(sun[0], sun[1] + 50) << int(sun[0]) << " " << int(sun[1]) << " " << int(sun[2]);
  EXPECT_GT(sun[0], sun[2] + 50);
  const Rgba8 border = pixelAt(image, onKite(-0.38, -0.2));
  EXPECT_GT(border[2], border[0] + 15) << int(border[0]) << " " << int(border[1]) << " " << int(border[2]);
  // Without its painting the kite is drawn in the fallback colour (orange, 230/120/60):
  // where the painting had its vermilion sun, the plain sail is orange — red over blue,
  // and far more green than the sun's. (Sampled inside the sail: at this resolution the
  // border is a pixel wide, and its pixels blend with the sky under multisampling.)
  m_renderer->clearKiteMeshes();
  m_renderer->render(m_snap, makeCamera(CameraMode::Chase, m_snap, 0));
  const Rgba8 plain = pixelAt(m_renderer->readPixels(), onKite(-0.14, 0.09));
  EXPECT_GT(plain[0], plain[2] + 40) << int(plain[0]) << " " << int(plain[1]) << " " << int(plain[2]);
  EXPECT_GT(plain[1], sun[1] + 20);
}

TEST_F(RenderPixels, HandBuiltMeshIsDrawnInItsTextureColour) {
  // A 2-triangle square of 0.6 m, textured solid green: what an imported mesh looks like to the renderer.
  MeshData mesh;
  for (const auto& [x, y] : {std::pair{-0.3f, -0.3f}, {0.3f, -0.3f}, {0.3f, 0.3f}, {-0.3f, 0.3f}}) {
    mesh.positionsBodyM.emplace_back(x, y, 0.0f);
    mesh.normalsBody.emplace_back(0.0f, 0.0f, 1.0f);
    mesh.uv.emplace_back(x + 0.5f, 0.5f - y);
    mesh.colours.push_back({255, 255, 255, 255});
  }
  mesh.indices = {0, 1, 2, 0, 2, 3};
  mesh.texture = Image::filled(8, 8, {20, 200, 40, 255});
  ASSERT_TRUE(m_renderer->setKiteMesh(0, mesh, "green square").ok());
  // An invalid mesh is refused with its name, and the square stays.
  MeshData bad = mesh;
  bad.indices = {0, 1, 9};
  const Status refused = m_renderer->setKiteMesh(0, bad, "broken.glb");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().describe().find("broken.glb"), std::string::npos);
  m_renderer->render(m_snap, makeCamera(CameraMode::Chase, m_snap, 0));
  const sim::KiteView& k = m_snap.kites[0];
  const Rgba8 c = pixelAt(m_renderer->readPixels(), k.positionWorldM);
  EXPECT_GT(c[1], c[0] + 60) << int(c[0]) << " " << int(c[1]) << " " << int(c[2]);
  EXPECT_GT(c[1], c[2] + 60);
}

TEST_F(RenderPixels, StringRunsFromTheHandToTheKite) {
  m_renderer->render(m_snap, makeCamera(CameraMode::Flyer, m_snap, 0));
  const Image image = m_renderer->readPixels();
  const auto& nodes = m_snap.kites[0].string.nodesWorldM;
  ASSERT_GT(nodes.size(), 4u);
  for (double f : {0.3, 0.5, 0.7}) {
    const auto p = m_renderer->project(nodes[static_cast<std::size_t>(f * static_cast<double>(nodes.size() - 1))]);
    ASSERT_TRUE(p.has_value());
    const int x = static_cast<int>(p->x()), y = static_cast<int>(p->y());
    ASSERT_TRUE(x > 20 && x < kW - 20 && y > 1 && y < kH - 1) << "string point off screen: " << x << "," << y;
    // The dark line is within a pixel of the projected node (the ribbon is ≥ 1.5 px wide);
    // 20 px to the side is the sky, clearly brighter (the line is dark brown).
    double darkest = 255.0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) darkest = std::min(darkest, luminance(image.at(x + dx, y + dy)));
    const double side = luminance(image.at(x + 20, y));
    EXPECT_LT(darkest, 0.7 * side) << "at fraction " << f << ": darkest " << darkest << ", beside " << side;
  }
}

TEST_F(RenderPixels, AfterACutTheKitesPieceOfLineIsDrawnToo) {
  // Cut the string half-way and let the pieces part for a tenth of a second: `string` is
  // then the flyer's piece (hand to cut), `freeString` the piece the kite carries away.
  auto world = sim::World::create(m_def);
  ASSERT_TRUE(world.ok()) << world.error().describe();
  for (int i = 0; i < 500; ++i) ASSERT_EQ((*world)->step(), sim::RunStatus::Ok);
  ASSERT_TRUE((*world)->cutString(0, 0.5).ok());
  for (int i = 0; i < 100; ++i) ASSERT_EQ((*world)->step(), sim::RunStatus::Ok);
  sim::WorldSnapshot cut;
  (*world)->snapshot(cut);
  const auto nodes = cut.kites[0].freeString.nodesWorldM;
  ASSERT_GT(nodes.size(), 4u) << "no free piece after the cut";
  const Camera camera = makeCamera(CameraMode::Flyer, cut, 0);
  auto darkestNear = [&](const Image& image, int x, int y) {
    double darkest = 255.0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) darkest = std::min(darkest, luminance(image.at(x + dx, y + dy)));
    return darkest;
  };
  m_renderer->render(cut, camera);
  const Image drawn = m_renderer->readPixels();
  ASSERT_TRUE(writePng(std::filesystem::temp_directory_path() / "tako-render-cut.png", drawn).ok());
  // The same frame with the free piece taken out of the snapshot: its pixels are sky.
  sim::WorldSnapshot without = cut;
  without.kites[0].freeString.nodesWorldM.clear();
  m_renderer->render(without, camera);
  const Image bare = m_renderer->readPixels();
  // Points from the cut (0) toward the bridle (1), short of the kite's tails near its end.
  for (double f : {0.2, 0.4, 0.6}) {
    const auto p = m_renderer->project(nodes[static_cast<std::size_t>(f * static_cast<double>(nodes.size() - 1))]);
    ASSERT_TRUE(p.has_value());
    const int x = static_cast<int>(p->x()), y = static_cast<int>(p->y());
    ASSERT_TRUE(x > 20 && x < kW - 20 && y > 1 && y < kH - 1) << "free piece off screen: " << x << "," << y;
    // As for the string: the dark line within a pixel of the node, clearly darker than the
    // sky 20 px beside it; without the free piece nothing dark is there.
    const double side = luminance(drawn.at(x + 20, y));
    EXPECT_LT(darkestNear(drawn, x, y), 0.7 * side) << "at fraction " << f;
    EXPECT_GT(darkestNear(bare, x, y), 0.9 * side) << "at fraction " << f << ": something else is drawn there";
  }
}

TEST_F(RenderPixels, MultisamplingIsWhatTheDefAsksOrAutoBySoftwareGl) {
  // Auto (0): none on a software rasteriser (these tests run on llvmpipe), 4 on a GPU.
  EXPECT_EQ(m_renderer->samples(), m_renderer->softwareGl() ? 1 : 4);
  auto withSamples = [](int samples) {
    RendererDef rd;
    rd.widthPx = kW;
    rd.heightPx = kH;
    rd.samples = samples;
    auto r = Renderer::create(rd);
    EXPECT_TRUE(r.ok()) << r.error().describe();
    return r.ok() ? (*r)->samples() : -1;
  };
  // 1 is really none (Mesa rounds a multisample count of 1 up to llvmpipe's 4), and 4 is 4
  // (llvmpipe's only multisample count, so any GL 3.3 driver has it).
  EXPECT_EQ(withSamples(1), 1);
  EXPECT_EQ(withSamples(4), 4);
  // Either way the frame has its sky and its string (the 4× one resolved).
  for (int samples : {1, 4}) {
    RendererDef rd;
    rd.widthPx = kW;
    rd.heightPx = kH;
    rd.samples = samples;
    auto r = Renderer::create(rd);
    ASSERT_TRUE(r.ok());
    (*r)->setTerrain(m_def.terrain);
    (*r)->render(m_snap, makeCamera(CameraMode::Flyer, m_snap, 0));
    const Image image = (*r)->readPixels();
    const Rgba8 sky = image.at(kW / 2, 2);
    EXPECT_GT(sky[2], sky[0] + 60) << samples << " samples";
    const auto p = (*r)->project(m_snap.kites[0].string.nodesWorldM[m_snap.kites[0].string.nodesWorldM.size() / 2]);
    ASSERT_TRUE(p.has_value());
    double darkest = 255.0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) darkest = std::min(darkest, luminance(image.at(static_cast<int>(p->x()) + dx, static_cast<int>(p->y()) + dy)));
    EXPECT_LT(darkest, 0.7 * luminance(image.at(static_cast<int>(p->x()) + 20, static_cast<int>(p->y())))) << samples << " samples";
    EXPECT_EQ((*r)->glErrorCount(), 0u) << (*r)->lastGlError();
  }
}

TEST_F(RenderPixels, OverlayPixelsOnlyWhenItIsOn) {
  const Camera camera = makeCamera(CameraMode::Chase, m_snap, 0);
  auto magentaPixels = [&](const DebugFrame* frame) {
    m_renderer->render(m_snap, camera, frame);
    const Image image = m_renderer->readPixels();
    int count = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const Rgba8 c = image.at(x, y);
        if (c[0] > 200 && c[1] < 90 && c[2] > 200) ++count;
      }
    return count;
  };
  DebugFrame frame;
  const Vec3 kite = m_snap.kites[0].positionWorldM;
  frame.arrows.push_back({kite, Vec3(0.0, 2.0, 0.0), Color{1, 0, 1, 1}, "test"});
  frame.lines.push_back({kite, kite + Vec3(0.0, 0.0, 1.5), Color{1, 0, 1, 1}, "test"});
  EXPECT_EQ(magentaPixels(nullptr), 0);
  EXPECT_GT(magentaPixels(&frame), 20);
}

TEST_F(RenderPixels, KiteCastsAShadowOnTheGround) {
  // Where the sun's ray through the kite's centre meets the flat ground (y = 0).
  const Vec3 sun = m_renderer->sunDirection();
  const Vec3 kite = m_snap.kites[0].positionWorldM;
  const Vec3 shadow = kite - sun * (kite.y() / sun.y());
  // Look straight down at it from 6 m: the kite's shadow fills the centre, open ground the corners.
  Camera down;
  down.eyeM = shadow + Vec3(0.0, 6.0, 0.0);
  down.targetM = shadow;
  down.up = Vec3::UnitX();
  down.fovYRad = degToRad(40.0);
  m_renderer->render(m_snap, down);
  const Image image = m_renderer->readPixels();
  const double centre = luminance(image.at(kW / 2, kH / 2));
  const double open = luminance(image.at(10, 10));
  EXPECT_LT(centre, 0.8 * open) << "centre " << centre << " open " << open;
}

// The ground is closed: from every camera over the hill (whose grid ends 40–200 m from
// the flyer, where the skirt takes over), no sky shows through it anywhere within 600 m.
// The skirt once met the grid in T-junctions; without multisampling the sky showed through
// as a dashed line across the field. Within 600 m the haze (d/(d+700 m), at most 0.9 of
// it) leaves grass greener than it is blue; the sky near the horizon is bluer than green.
TEST_F(RenderPixels, NoSkyShowsThroughTheGround) {
  auto def = assets::loadWorldDef(std::filesystem::path(TAKO_SOURCE_DIR) / "content/scenarios/hill-unsteady.json");
  ASSERT_TRUE(def.ok()) << def.error().describe();
  auto world = sim::World::create(*def);
  ASSERT_TRUE(world.ok()) << world.error().describe();
  sim::WorldSnapshot snap;
  (*world)->snapshot(snap);
  m_renderer->setTerrain(def->terrain);
  OrbitState orbit;
  for (const CameraMode mode : {CameraMode::Flyer, CameraMode::Orbit, CameraMode::Chase}) {
    const Camera camera = makeCamera(mode, snap, 0, orbit);
    // Only the ground: no flyer figure (an indigo coat), kite or line in the way.
    sim::WorldSnapshot ground = snap;
    ground.kites.clear();
    m_renderer->render(ground, camera);
    const Image image = m_renderer->readPixels();
    Vec3 forward = camera.targetM - camera.eyeM;
    forward.y() = 0.0;
    ASSERT_GT(forward.norm(), 1e-6);
    const Vec3 far = camera.eyeM + 600.0 * forward.normalized();
    const auto horizon = m_renderer->project(Vec3(far.x(), def->terrain.minHeightM(), far.z()));
    ASSERT_TRUE(horizon.has_value());
    const int firstRow = std::clamp(static_cast<int>(horizon->y()) + 2, 0, kH);
    int holes = 0;
    for (int y = firstRow; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const Rgba8 c = image.at(x, y);
        if (c[2] > c[1]) ++holes;
      }
    EXPECT_EQ(holes, 0) << "camera " << static_cast<int>(mode) << ", rows " << firstRow << "–" << kH;
  }
}

// Real-time play draws straight into the window's framebuffer (no full-screen copy): the
// frame there is the one drawn into the renderer's own framebuffer, in colour (the window
// has no alpha channel), kite, string, shadow and the silhouette pass (which copies the
// window's colour and depth) included, and with no GL error.
TEST_F(RenderPixels, DrawingToTheWindowGivesTheSameFrame) {
  for (const CameraMode mode : {CameraMode::Flyer, CameraMode::Chase}) {
    const Camera camera = makeCamera(mode, m_snap, 0);
    ASSERT_FALSE(m_renderer->drawToWindow(false));
    m_renderer->render(m_snap, camera);
    const Image own = m_renderer->readPixels();
    // llvmpipe has no multisampling here, so nothing stands in the way.
    ASSERT_TRUE(m_renderer->drawToWindow(true));
    m_renderer->render(m_snap, camera);
    const Image window = m_renderer->readPixels();
    m_renderer->drawToWindow(false);
    int largest = 0, differing = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        int pixel = 0;
        for (std::size_t ch = 0; ch < 3; ++ch) pixel = std::max(pixel, std::abs(own.at(x, y)[ch] - window.at(x, y)[ch]));
        largest = std::max(largest, pixel);
        differing += pixel > 0 ? 1 : 0;
      }
    // llvmpipe blends into (and the silhouette pass copies from) an RGBA and the window's
    // BGRX storage in different code, which rounds a few blended edge pixels of the kite
    // and line the other way: once in the blend and once in the copy, so by at most 2/255
    // (measured: 1 or 2 depending on the scene), and only on edge pixels (measured: under
    // 100 of 57 600; 1 % would be a different picture, not rounding).
    EXPECT_LE(largest, 2) << "camera " << static_cast<int>(mode);
    EXPECT_LE(differing, kW * kH / 100) << "camera " << static_cast<int>(mode);
  }
}

// Far ground is drawn with fewer, larger triangles (its colour and light come from a
// texture): on the flat field the flyer's whole frame, sky and figures included, takes
// under a quarter of the full terrain grid's triangles (the frustum alone leaves about
// 40 % of them), and no sky shows through the ground between the coarse chunks, the
// fine ones and the skirt.
TEST_F(RenderPixels, FarFlatGroundIsDrawnCoarseAndClosed) {
  const Heightfield& t = m_def.terrain;
  const std::size_t stride = std::max<std::size_t>(1, (std::max(t.countX(), t.countZ()) + 159) / 160);
  const double fullGridTriangles = 2.0 * static_cast<double>((t.countX() - 1) / stride) * static_cast<double>((t.countZ() - 1) / stride);
  sim::WorldSnapshot ground = m_snap;
  ground.kites.clear();
  const Camera camera = makeCamera(CameraMode::Flyer, m_snap, 0);
  const FrameInfo info = m_renderer->render(ground, camera);
  EXPECT_LT(static_cast<double>(info.triangles), 0.25 * fullGridTriangles);
  const Image image = m_renderer->readPixels();
  Vec3 forward = camera.targetM - camera.eyeM;
  forward.y() = 0.0;
  const Vec3 far = camera.eyeM + 600.0 * forward.normalized();
  const auto horizon = m_renderer->project(Vec3(far.x(), t.minHeightM(), far.z()));
  ASSERT_TRUE(horizon.has_value());
  int holes = 0;
  for (int y = std::clamp(static_cast<int>(horizon->y()) + 2, 0, kH); y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (image.at(x, y)[2] > image.at(x, y)[1]) ++holes;
  EXPECT_EQ(holes, 0);
}

}  // namespace
}  // namespace tako::render
