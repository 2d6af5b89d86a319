#include "TestSupport.h"

#include <string>

namespace tako::aero {
namespace {

using test::kiteDef;
using test::writeTemp;

TEST(KiteDef, ShipsThePapersThreeKites) {
  const KiteDef r = kiteDef("rectangle");
  EXPECT_EQ(r.pitchSet.size(), 1u);
  EXPECT_TRUE(r.rollSet.empty());  // one rectangle serves both sets
  EXPECT_EQ(r.tails.size(), 2u);
  EXPECT_NEAR(outlineOf(r).widthM(), 0.8, 1e-12);
  EXPECT_NEAR(outlineOf(r).heightM(), 1.2, 1e-12);
  const KiteDef d = kiteDef("diamond");
  EXPECT_EQ(d.pitchSet.size(), 5u);
  EXPECT_EQ(d.rollSet.size(), 5u);
  EXPECT_EQ(d.tails.size(), 1u);
  const KiteDef y = kiteDef("yakko");
  EXPECT_EQ(y.pitchSet.size(), 3u);
  EXPECT_EQ(y.rollSet.size(), 2u);
  EXPECT_EQ(y.tails.size(), 2u);
  EXPECT_NEAR(outlineOf(y).widthM(), 1.0, 1e-12);
  EXPECT_NEAR(outlineOf(y).heightM(), 0.8, 1e-12);
}

TEST(KiteDef, DefaultsAreTheRealGear) {
  const KiteDef r = kiteDef("diamond");  // the diamond file leaves line and tail data out
  EXPECT_DOUBLE_EQ(r.line.diameterM, 0.001);
  EXPECT_DOUBLE_EQ(r.line.massPerMKg, 0.001);
  EXPECT_DOUBLE_EQ(r.line.dragCoefficient, 1.2);
  EXPECT_DOUBLE_EQ(r.tails[0].lengthM, 0.8);
  EXPECT_DOUBLE_EQ(r.tails[0].widthM, 0.05);
  EXPECT_DOUBLE_EQ(r.tails[0].massKg, 0.005);
  EXPECT_EQ(r.tails[0].segments, 10);
  EXPECT_DOUBLE_EQ(r.tails[0].crossFlowCd, 1.2);
  EXPECT_DOUBLE_EQ(r.tails[0].tangentialCf, 0.1);
  EXPECT_DOUBLE_EQ(r.frame.sectionWidthM, 0.016);
  EXPECT_DOUBLE_EQ(r.frame.youngsModulusGpa, 1.0);
  EXPECT_EQ(r.coefficientModel, CoefficientModel::Bounded);
}

TEST(KiteDef, RectangleMassPropertiesFromTheSail) {
  // 0.8 × 1.2 m at 0.2 kg/m²: 0.192 kg (MODEL.md: "rectangle ≈ 0.19 kg"), a thin plate's inertia.
  const KiteDef def = kiteDef("rectangle");
  const KiteMassProperties m = computeMassProperties(def);
  EXPECT_NEAR(m.massKg, 0.192, 1e-12);
  EXPECT_NEAR(m.cgM.norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.inertiaBodyKgM2(0, 0), 0.192 * 1.44 / 12.0, 1e-12);
  EXPECT_NEAR(m.inertiaBodyKgM2(1, 1), 0.192 * 0.64 / 12.0, 1e-12);
  EXPECT_NEAR(m.inertiaBodyKgM2(2, 2), 0.192 * 2.08 / 12.0, 1e-12);
  EXPECT_NEAR(m.inertiaBodyKgM2(0, 1), 0.0, 1e-15);
  // Bridle 0.3·c below the top edge, centred: body y = 0.6 − 0.36.
  EXPECT_NEAR((bridleBodyM(def, m) - Vec3(0.0, 0.24, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((tailAttachBodyM(def, m)[1] - Vec3(0.4, -0.6, 0.0)).norm(), 0.0, 1e-12);
}

TEST(KiteDef, YakkoCentreOfGravitySitsUpTowardTheSleeves) {
  // Sleeves 2 × 0.09 m² at y = 0.25, body 0.32 m² at y = 0: CG y = 0.18·0.25/0.5 = 0.09.
  const KiteDef def = kiteDef("yakko");
  const KiteMassProperties m = computeMassProperties(def);
  EXPECT_NEAR(m.massKg, 0.1, 1e-12);
  EXPECT_NEAR(m.cgM.y(), 0.09, 1e-12);
  EXPECT_NEAR(m.cgM.x(), 0.0, 1e-12);
  EXPECT_NEAR(bridleBodyM(def, m).y(), 0.16 - 0.09, 1e-12);
}

TEST(KiteDef, SparMassMovesTheCgAndAddsARodsInertia) {
  KiteDef def = kiteDef("rectangle");
  def.frame.linearDensityKgPerM = 0.1;
  def.frame.spars = {{Vec2(-0.4, 0.3), Vec2(0.4, 0.3)}};
  const KiteMassProperties m = computeMassProperties(def);
  const double ms = 0.08, mp = 0.192;
  EXPECT_NEAR(m.massKg, mp + ms, 1e-12);
  EXPECT_NEAR(m.cgM.y(), ms * 0.3 / (mp + ms), 1e-12);
  // Rod along x: m L²/12 about y and z; both pieces shifted to the common CG.
  const double cg = m.cgM.y();
  const double ixx = mp * 1.44 / 12.0 + mp * cg * cg + ms * (0.3 - cg) * (0.3 - cg);
  EXPECT_NEAR(m.inertiaBodyKgM2(0, 0), ixx, 1e-12);
  EXPECT_NEAR(m.inertiaBodyKgM2(1, 1), mp * 0.64 / 12.0 + ms * 0.64 / 12.0, 1e-12);
}

// Loads `text` as a kite file and returns its error (failing the test if it loads).
Error kiteError(const std::string& text) {
  const auto path = writeTemp("bad-kite.json", text);
  auto r = loadKiteFile(path);
  EXPECT_FALSE(r.ok()) << text;
  if (r.ok()) return {};
  EXPECT_EQ(r.error().file, path.string());
  return r.error();
}

std::string kiteText(const std::string& pitchSet, const std::string& extra = "",
                     const std::string& bridle = "[0, 0.2, 0]") {
  return R"({"name": "t", "pitch_set": )" + pitchSet + R"(, "bridle_m": )" + bridle + extra + "}";
}

TEST(KiteDef, OverlappingRectanglesAreNamed) {
  const Error e =
      kiteError(kiteText(R"([{"center_m": [0, 0], "size_m": [1, 1]}, {"center_m": [0.5, 0], "size_m": [1, 1]}])"));
  EXPECT_EQ(e.field, "pitch_set[1]");
  EXPECT_NE(e.message.find("overlaps"), std::string::npos);
}

TEST(KiteDef, TouchingRectanglesAreFine) {
  auto r = loadKiteFile(
      writeTemp("ok-kite.json",
                kiteText(R"([{"center_m": [-0.5, 0], "size_m": [1, 1]}, {"center_m": [0.5, 0], "size_m": [1, 1]}])")));
  EXPECT_TRUE(r.ok()) << r.error().describe();
}

TEST(KiteDef, ZeroSizeRectangleIsNamed) {
  const Error e = kiteError(kiteText(R"([{"center_m": [0, 0], "size_m": [0, 1]}])"));
  EXPECT_EQ(e.field, "pitch_set[0].size_m[0]");
}

TEST(KiteDef, BridleOffTheKiteIsNamed) {
  const Error e = kiteError(kiteText(R"([{"center_m": [0, 0], "size_m": [1, 1]}])", "", "[0, 0.7, 0]"));
  EXPECT_EQ(e.field, "bridle_m");
  EXPECT_NE(e.message.find("off the kite"), std::string::npos);
}

TEST(KiteDef, NegativeMassIsNamed) {
  const Error e =
      kiteError(kiteText(R"([{"center_m": [0, 0], "size_m": [1, 1]}])", R"(, "areal_density_kg_m2": -0.2)"));
  EXPECT_EQ(e.field, "areal_density_kg_m2");
  const Error t = kiteError(kiteText(R"([{"center_m": [0, 0], "size_m": [1, 1]}])",
                                     R"(, "tails": [{"attach_m": [0, -0.5], "mass_kg": -1}])"));
  EXPECT_EQ(t.field, "tails[0].mass_kg");
}

TEST(KiteDef, UnknownCoefficientModelIsNamed) {
  const Error e =
      kiteError(kiteText(R"([{"center_m": [0, 0], "size_m": [1, 1]}])", R"(, "coefficient_model": "wang")"));
  EXPECT_EQ(e.field, "coefficient_model");
  EXPECT_NE(e.message.find("\"bounded\""), std::string::npos);
}

TEST(KiteDef, TailOffTheKiteAndMismatchedSetsAreNamed) {
  Error e =
      kiteError(kiteText(R"([{"center_m": [0, 0], "size_m": [1, 1]}])", R"(, "tails": [{"attach_m": [0, -0.6]}])"));
  EXPECT_EQ(e.field, "tails[0].attach_m");
  e = kiteError(kiteText(R"([{"center_m": [0, 0], "size_m": [1, 1]}])",
                         R"(, "roll_set": [{"center_m": [0, 0], "size_m": [1, 0.5]}])"));
  EXPECT_EQ(e.field, "roll_set");
}

TEST(KiteDef, UnknownFieldIsNamed) {
  const Error e = kiteError(kiteText(R"([{"center_m": [0, 0], "size_m": [1, 1], "cell": [2, 2]}])"));
  EXPECT_EQ(e.field, "pitch_set[0].cell");
}

TEST(KiteDef, ModelOverrideReplacesTheFilesModel) {
  const KiteDef def = kiteDef("rectangle");
  auto paper = KiteAero::create(def, test::tables(), CoefficientModel::Paper);
  auto own = KiteAero::create(def, test::tables());
  ASSERT_TRUE(paper.ok() && own.ok());
  EXPECT_EQ(paper->model(), CoefficientModel::Paper);
  EXPECT_EQ(own->model(), CoefficientModel::Bounded);
  EXPECT_GT(paper->coefficientsAt(kPi / 2.0).cd, 2.0);  // 2·CD(45°) ≈ 2.38
  EXPECT_LT(own->coefficientsAt(kPi / 2.0).cd, 1.3);    // ≈ 1.17
}

}  // namespace
}  // namespace tako::aero
