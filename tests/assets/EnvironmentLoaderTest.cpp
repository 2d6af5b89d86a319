#include "tako/assets/EnvironmentLoader.h"
#include "tako/fluid/WindField.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tako::assets {
namespace {

namespace fs = std::filesystem;

const fs::path kShipped = fs::path(TAKO_SOURCE_DIR) / "content" / "environments";

// A scratch folder per test, removed afterwards.
class EnvironmentLoaderFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::temp_directory_path() / ("tako-assets-" + std::to_string(::getpid()) + "-" +
                                         std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override { fs::remove_all(m_dir); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(m_dir / name, std::ios::binary) << text;
    return m_dir / name;
  }
  std::string coastWith(const std::string& image, int widthPx) {
    return R"({"name":"c","terrain":{"type":"heightmap","heightmap":{"image":")" + image + R"(","width_px":)" +
           std::to_string(widthPx) + R"(,"height_px":65,"extent_x_m":128,"vertical_scale_m":6}},"wind":{"speed_mps":7}})";
  }
  fs::path m_dir;
};

TEST(EnvironmentLoader, LoadsEveryShippedEnvironmentByName) {
  for (const char* name : {"flat-field", "hill", "coast"}) {
    auto env = loadEnvironment(name);
    ASSERT_TRUE(env.ok()) << env.error().describe();
    EXPECT_EQ(env->def.name, name);
    EXPECT_FALSE(env->terrain.empty());
  }
}

TEST(EnvironmentLoader, CoastHeightmapIsDecodedToItsDeclaredGeometry) {
  auto env = loadEnvironment("coast");
  ASSERT_TRUE(env.ok()) << env.error().describe();
  const Heightfield& h = env->terrain;
  EXPECT_EQ(h.countX(), 65u);
  EXPECT_EQ(h.countZ(), 65u);
  EXPECT_DOUBLE_EQ(h.spacingM(), 2.0);    // 128 m over 64 pixel steps
  EXPECT_DOUBLE_EQ(h.originXM(), -64.0);  // centred on the flyer at x = 0
  // The image: sea (level 0) upwind, dunes rising to ~0.85–1.0 of the 6 m scale downwind.
  EXPECT_NEAR(h.heightAt(-60.0, 0.0), 0.0, 0.01);
  EXPECT_GT(h.heightAt(60.0, 0.0), 4.5);
  EXPECT_LE(h.maxHeightM(), 6.0 + 1e-9);
  EXPECT_GE(h.minHeightM(), 0.0);
}

TEST(EnvironmentLoader, HillTerrainComesFromTheAnalyticShapes) {
  auto env = loadEnvironment("hill");
  ASSERT_TRUE(env.ok());
  const auto& s = env->def.terrain.shapes.at(0);
  EXPECT_NEAR(env->terrain.heightAt(s.xM, s.zM), s.heightM, 1e-9);
}

TEST_F(EnvironmentLoaderFiles, MissingHeightmapNamesFileAndField) {
  const auto file = write("env.json", coastWith("nothere.png", 65));
  auto env = loadEnvironmentFile(file);
  ASSERT_FALSE(env.ok());
  const std::string msg = env.error().describe();
  EXPECT_NE(msg.find("env.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("terrain.heightmap.image"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nothere.png"), std::string::npos) << msg;
}

TEST_F(EnvironmentLoaderFiles, UnreadableHeightmapNamesFileAndField) {
  write("broken.png", "this is not a PNG file at all");
  const auto file = write("env.json", coastWith("broken.png", 65));
  auto env = loadEnvironmentFile(file);
  ASSERT_FALSE(env.ok());
  const std::string msg = env.error().describe();
  EXPECT_NE(msg.find("terrain.heightmap.image"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot read"), std::string::npos) << msg;
}

TEST_F(EnvironmentLoaderFiles, HeightmapOfTheWrongSizeNamesTheField) {
  fs::copy_file(kShipped / "coast-heightmap.png", m_dir / "map.png");
  const auto file = write("env.json", coastWith("map.png", 64));
  auto env = loadEnvironmentFile(file);
  ASSERT_FALSE(env.ok());
  const std::string msg = env.error().describe();
  EXPECT_NE(msg.find("env.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("terrain.heightmap.width_px"), std::string::npos) << msg;
  EXPECT_NE(msg.find("65 x 65"), std::string::npos) << msg;
}

// stb_image grows its buffer to an IDAT chunk's declared length before reading it: the
// fuzzer's 79-byte PNG declaring a 1.7 GB chunk (tests/fuzz/crashes/heightmap/
// idat-length-1.7gb.png) allocated 1.7 GB before failing. A chunk longer than the file is
// now refused before decoding, naming the field; so is a PNG cut short.
TEST_F(EnvironmentLoaderFiles, APngChunkLongerThanTheFileIsRefusedBeforeDecoding) {
  std::ostringstream read;
  read << std::ifstream(kShipped / "coast-heightmap.png", std::ios::binary).rdbuf();
  const std::string png = read.str();
  const std::size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  ASSERT_GE(idat, 4u);
  // The first IDAT's length (the 4 bytes before its type) set to 0x7FFF0000 bytes.
  std::string huge = png;
  huge[idat - 4] = '\x7f';
  huge[idat - 3] = '\xff';
  huge[idat - 2] = '\0';
  huge[idat - 1] = '\0';
  write("huge-chunk.png", huge);
  auto env = loadEnvironmentFile(write("env.json", coastWith("huge-chunk.png", 65)));
  ASSERT_FALSE(env.ok());
  std::string msg = env.error().describe();
  EXPECT_NE(msg.find("terrain.heightmap.image"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a chunk declares 2147418112 bytes"), std::string::npos) << msg;

  write("cut.png", png.substr(0, png.size() / 2));
  env = loadEnvironmentFile(write("env2.json", coastWith("cut.png", 65)));
  ASSERT_FALSE(env.ok());
  msg = env.error().describe();
  EXPECT_NE(msg.find("truncated or corrupt"), std::string::npos) << msg;

  // The untouched file still loads.
  write("whole.png", png);
  EXPECT_TRUE(loadEnvironmentFile(write("env3.json", coastWith("whole.png", 65))).ok());
}

TEST_F(EnvironmentLoaderFiles, BadFieldsReportTheFile) {
  const auto file = write("env.json", R"({"name":"t","solver":{"cells":129},"terrain":{"type":"flat"},"wind":{"speed_mps":5}})");
  auto env = loadEnvironmentFile(file);
  ASSERT_FALSE(env.ok());
  EXPECT_NE(env.error().describe().find("solver.cells"), std::string::npos);
  EXPECT_NE(env.error().describe().find("env.json"), std::string::npos);
}

// A flyer the physics' float positions cannot hold (the content fuzzing's x = 1e300 m)
// is refused, naming the field; 10 km is still accepted.
TEST_F(EnvironmentLoaderFiles, AFlyerFarFromTheOriginIsRefused) {
  auto withFlyer = [&](const std::string& flyer) {
    return loadEnvironmentFile(write("env.json", R"({"name":"t","flyer":)" + flyer +
                                                     R"(,"terrain":{"type":"flat"},"wind":{"speed_mps":5}})"));
  };
  auto far = withFlyer(R"({"x_m":1e300,"z_m":0})");
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.error().describe().find("flyer.x_m"), std::string::npos) << far.error().describe();
  EXPECT_NE(far.error().describe().find("env.json"), std::string::npos) << far.error().describe();
  auto farZ = withFlyer(R"({"x_m":0,"z_m":-20000})");
  ASSERT_FALSE(farZ.ok());
  EXPECT_NE(farZ.error().describe().find("flyer.z_m"), std::string::npos) << farZ.error().describe();
  EXPECT_TRUE(withFlyer(R"({"x_m":10000,"z_m":-10000})").ok());
}

// A grid and iteration cap whose worst wind step would take minutes is refused, and the
// message says how many iterations the grid allows; the parser's own ranges still hold.
TEST_F(EnvironmentLoaderFiles, ASolverThatCouldTakeMinutesAStepIsRefused) {
  auto withSolver = [&](const std::string& solver) {
    return loadEnvironmentFile(write("env.json", R"({"name":"t","solver":)" + solver +
                                                     R"(,"terrain":{"type":"flat"},"wind":{"speed_mps":5}})"));
  };
  auto slow = withSolver(R"({"cells":128,"max_iterations":100000})");
  ASSERT_FALSE(slow.ok());
  const std::string msg = slow.error().describe();
  EXPECT_NE(msg.find("solver.max_iterations"), std::string::npos) << msg;
  EXPECT_NE(msg.find("max_iterations <= 64"), std::string::npos) << msg;  // 2^27 / 128^3
  // 128 cells at the default 200 iterations is over the budget too; at 64 it is inside.
  EXPECT_FALSE(withSolver(R"({"cells":128})").ok());
  EXPECT_TRUE(withSolver(R"({"cells":128,"max_iterations":64})").ok());
  EXPECT_FALSE(withSolver(R"({"cells":64,"max_iterations":513})").ok());
  EXPECT_TRUE(withSolver(R"({"cells":64,"max_iterations":512})").ok());
  // The paper's 16 cells may iterate up to 2^27 / 16^3 = 32768 times.
  EXPECT_TRUE(withSolver(R"({"cells":16,"max_iterations":32768})").ok());
  EXPECT_FALSE(withSolver(R"({"cells":16,"max_iterations":32769})").ok());
}

TEST(EnvironmentLoader, UnknownOrUnsafeNames) {
  EXPECT_FALSE(loadEnvironment("no-such-place").ok());
  EXPECT_FALSE(loadEnvironment("../environments/hill").ok());
  EXPECT_NE(loadEnvironment("no-such-place").error().describe().find("no-such-place"), std::string::npos);
}

}  // namespace
}  // namespace tako::assets

namespace tako::assets {
namespace {

// The loaded coast drives a wind grid: the heightmap's dunes are solid cells, the
// projection holds its tolerance in the gusty onshore wind.
TEST(EnvironmentLoader, CoastDrivesTheWindGrid) {
  auto env = loadEnvironment("coast");
  ASSERT_TRUE(env.ok()) << env.error().describe();
  fluid::WindField wind(env->def, env->terrain, Rng(5));
  int solids = 0;
  const auto& v = wind.velocity();
  for (int k = 0; k < v.nz; ++k)
    for (int j = 0; j < v.ny; ++j)
      for (int i = 0; i < v.nx; ++i) solids += wind.isSolid(i, j, k) ? 1 : 0;
  EXPECT_GT(solids, 0);
  for (int i = 0; i < 50; ++i) {
    wind.step(0.01);
    EXPECT_LE(wind.stats().relativeResidual(), env->def.solver.tolerance);
  }
}

}  // namespace
}  // namespace tako::assets
