#include "TestEnvironments.h"

#include <gtest/gtest.h>

namespace tako::fluid {
namespace {

using test::shippedDef;

const char* kMinimal = R"({
  "name": "t",
  "terrain": { "type": "flat" },
  "wind": { "speed_mps": 5 }
})";

TEST(EnvironmentDef, ShippedFilesParse) {
  for (const char* name : {"flat-field", "hill", "coast"}) {
    const auto path = std::string(TAKO_SOURCE_DIR) + "/content/environments/" + name + ".json";
    auto def = parseEnvironmentText(test::readText(path), path);
    ASSERT_TRUE(def.ok()) << def.error().describe();
    EXPECT_EQ(def->name, name);
    EXPECT_EQ(def->solver.cells, 16);
  }
  EXPECT_EQ(shippedDef("hill").terrain.kind, TerrainKind::Shapes);
  EXPECT_EQ(shippedDef("coast").terrain.kind, TerrainKind::Heightmap);
  EXPECT_DOUBLE_EQ(shippedDef("coast").wind.gust.amplitudeFraction, 0.2);
}

TEST(EnvironmentDef, DefaultsMatchTheStruct) {
  auto def = parseEnvironmentText(kMinimal, "min.json");
  ASSERT_TRUE(def.ok()) << def.error().describe();
  const EnvironmentDef d;
  EXPECT_EQ(def->solver.cells, d.solver.cells);
  EXPECT_DOUBLE_EQ(def->wind.directionDeg, d.wind.directionDeg);
  EXPECT_DOUBLE_EQ(def->wind.roughnessLengthM, d.wind.roughnessLengthM);
  EXPECT_DOUBLE_EQ(def->domain.defaultLineLengthM, d.domain.defaultLineLengthM);
  EXPECT_DOUBLE_EQ(def->wind.speedMps, 5.0);
}

// Each bad input must fail with the file and the field in the message.
void expectError(const std::string& text, const std::string& field) {
  auto def = parseEnvironmentText(text, "bad.json");
  ASSERT_FALSE(def.ok()) << "accepted: " << text;
  const std::string msg = def.error().describe();
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find(field), std::string::npos) << msg;
}

TEST(EnvironmentDef, GridSizeOutOfRange) {
  expectError(R"({"name":"t","solver":{"cells":200},"terrain":{"type":"flat"},"wind":{"speed_mps":5}})", "solver.cells");
  expectError(R"({"name":"t","solver":{"cells":3},"terrain":{"type":"flat"},"wind":{"speed_mps":5}})", "solver.cells");
}

TEST(EnvironmentDef, DomainMustHavePositiveSize) {
  expectError(R"({"name":"t","domain":{"size_m":[0,10,10]},"terrain":{"type":"flat"},"wind":{"speed_mps":5}})", "domain.size_m");
  expectError(R"({"name":"t","domain":{"size_m":[10,-1,10]},"terrain":{"type":"flat"},"wind":{"speed_mps":5}})", "domain.size_m");
}

TEST(EnvironmentDef, NanWindSpeedIsRejected) {
  expectError(R"({"name":"t","terrain":{"type":"flat"},"wind":{"speed_mps":NaN}})", "speed_mps");
}

TEST(EnvironmentDef, OtherBadFields) {
  expectError(R"({"name":"t","terrain":{"type":"flat"},"wind":{"speed_mps":5,"roughness_length_m":20}})", "wind.roughness_length_m");
  expectError(R"({"name":"t","terrain":{"type":"heightmap"},"wind":{"speed_mps":5}})", "terrain.heightmap");
  expectError(R"({"name":"t","terrain":{"type":"flat"},"wind":{"speed_mps":5,"gust":{"amplitude":0.1}}})", "wind.gust.amplitude");
  expectError(R"({"name":"t","terrain":{"type":"shapes","shapes":[{"type":"gaussian_hill","x_m":0,"z_m":0,"height_m":3,"width_m":0}]},"wind":{"speed_mps":5}})",
              "terrain.shapes[0].width_m");
}

TEST(EnvironmentDef, HillTerrainPeaksWhereDeclared) {
  const auto def = shippedDef("hill");
  const Heightfield h = buildAnalyticTerrain(def);
  const auto& hill = def.terrain.shapes.at(0);
  // At the centre the Gaussian is exactly its height; one width away exp(-1/2) of it.
  EXPECT_NEAR(h.heightAt(hill.xM, hill.zM), hill.heightM, 1e-9);
  EXPECT_NEAR(h.heightAt(hill.xM + hill.widthM, hill.zM), hill.heightM * std::exp(-0.5), 0.05);  // bilinear between 1 m samples
  EXPECT_NEAR(h.heightAt(def.flyerXM - 150.0, 0.0), 0.0, 1e-9);
}

TEST(EnvironmentDef, HeightmapSizeMismatchNamesTheField) {
  auto def = shippedDef("coast");
  std::vector<double> levels(10 * 10, 0.5);
  auto h = heightfieldFromLevels(def, 10, 10, levels, "coast.json");
  ASSERT_FALSE(h.ok());
  EXPECT_NE(h.error().describe().find("terrain.heightmap.width_px"), std::string::npos);
  EXPECT_NE(h.error().describe().find("coast.json"), std::string::npos);
}

TEST(EnvironmentDef, DomainFollowsTheLineLength) {
  const auto def = shippedDef("flat-field");
  const Heightfield h = buildAnalyticTerrain(def);
  // The paper's box: 2·(L + 1) m wide, here with the 1 m margin.
  const Domain d = resolveDomain(def, h, 50.0);
  EXPECT_DOUBLE_EQ(d.sizeM.x(), 2.0 * 51.0);
  EXPECT_DOUBLE_EQ(d.sizeM.z(), 2.0 * 51.0);
  EXPECT_DOUBLE_EQ(d.sizeM.y(), 51.0);
  EXPECT_DOUBLE_EQ(d.originM.x(), -51.0);
  const Domain fallback = resolveDomain(def, h);
  EXPECT_DOUBLE_EQ(fallback.sizeM.x(), 2.0 * (def.domain.defaultLineLengthM + 1.0));
}

}  // namespace
}  // namespace tako::fluid
