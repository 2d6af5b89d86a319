#include "TestSupport.h"

#include <string>

namespace tako::aero {
namespace {

using test::writeTemp;

// A valid 0–45° table in 1° steps, with row `badRow` (1-based among data rows) replaced.
std::string table(int badRow = -1, const std::string& replacement = "") {
  std::string s = "# comment\nalpha_deg,cl,cd\n";
  for (int a = 0; a <= 45; ++a) {
    if (a + 1 == badRow) {
      s += replacement + "\n";
      continue;
    }
    s += std::to_string(a) + "," + std::to_string(0.03 * a) + "," + std::to_string(0.02 * a) + "\n";
  }
  return s;
}

Error loadError(const std::string& name, const std::string& text) {
  const auto path = writeTemp(name, text);
  auto r = loadLiftDragTable(path, 0.68);
  EXPECT_FALSE(r.ok()) << name;
  if (r.ok()) return {};
  EXPECT_EQ(r.error().file, path.string());
  return r.error();
}

TEST(Csv, AGoodTableLoads) {
  auto r = loadLiftDragTable(writeTemp("good.csv", table()), 0.68);
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(r->cl.size(), 46u);
  EXPECT_DOUBLE_EQ(r->cl[10], 0.3);
}

TEST(Csv, NonFiniteNumberNamesLineAndColumn) {
  // Data row 11 is file line 13 (a comment and the header come first).
  const Error e = loadError("nan.csv", table(11, "10,nan,0.1"));
  EXPECT_EQ(e.field, "line 13, column cl");
  EXPECT_NE(e.message.find("finite"), std::string::npos);
}

TEST(Csv, TextIsNotANumber) {
  const Error e = loadError("text.csv", table(5, "4,0.1,abc"));
  EXPECT_EQ(e.field, "line 7, column cd");
}

TEST(Csv, AlphaMustIncrease) {
  const Error e = loadError("order.csv", table(5, "2,0.1,0.1"));
  EXPECT_EQ(e.field, "line 7, column alpha_deg");
  EXPECT_NE(e.message.find("increase"), std::string::npos);
}

TEST(Csv, AGapIsAnError) {
  const Error e = loadError("gap.csv", table(5, "4.5,0.1,0.1"));
  EXPECT_EQ(e.field, "line 7, column alpha_deg");
  EXPECT_NE(e.message.find("gap"), std::string::npos);
}

TEST(Csv, MissingColumnAndWrongHeader) {
  Error e = loadError("short.csv", table(3, "2,0.1"));
  EXPECT_EQ(e.field, "line 5");
  e = loadError("header.csv", "alpha_deg,cd,cl\n0,0,0\n1,0,0\n");
  EXPECT_EQ(e.field, "line 1");
  EXPECT_NE(e.message.find("alpha_deg,cl,cd"), std::string::npos);
}

TEST(Csv, RangeMustBe0To45) {
  std::string s = "alpha_deg,cl,cd\n";
  for (int a = 0; a <= 40; ++a) s += std::to_string(a) + ",0,0\n";
  const Error e = loadError("range.csv", s);
  EXPECT_NE(e.message.find("end at 45"), std::string::npos);
}

TEST(Csv, MissingFile) {
  auto r = loadLiftDragTable("/nonexistent/table.csv", 0.68);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "/nonexistent/table.csv");
}

TEST(Csv, WorkingPointMustNotDecrease) {
  std::string s = "alpha_deg,r\n";
  for (int a = 20; a <= 90; ++a)
    s += std::to_string(a) + "," + std::to_string(a == 50 ? 0.3 : 0.2873 + (a - 20) * 0.003) + "\n";
  auto r = loadWorkingPointTable(writeTemp("r.csv", s));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "line 32, column r");
}

}  // namespace
}  // namespace tako::aero
