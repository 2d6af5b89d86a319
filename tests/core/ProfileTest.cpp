#include "tako/core/Profile.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace tako {
namespace {

void work() { TAKO_PROFILE_SCOPE("test.work"); }

TEST(Profile, CountsCallsPerName) {
  profile::reset();
  for (int i = 0; i < 5; ++i) work();
  const auto entries = profile::snapshot();
  auto it = std::find_if(entries.begin(), entries.end(), [](const auto& e) { return e.name == "test.work"; });
  ASSERT_NE(it, entries.end());
  EXPECT_EQ(it->calls, 5u);
  EXPECT_GE(it->totalS, 0.0);
  profile::reset();
  const auto after = profile::snapshot();
  it = std::find_if(after.begin(), after.end(), [](const auto& e) { return e.name == "test.work"; });
  EXPECT_EQ(it->calls, 0u);
}

}  // namespace
}  // namespace tako
