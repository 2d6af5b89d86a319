#include "tako/core/DebugDraw.h"

#include <gtest/gtest.h>

namespace tako {
namespace {

TEST(DebugDraw, PublishSwapsFrames) {
  DebugDrawQueue q;
  q.line(Vec3::Zero(), Vec3::UnitX(), {}, "test");
  q.arrow(Vec3::Zero(), Vec3::UnitY(), {}, "test");
  EXPECT_EQ(q.published().size(), 0u);  // nothing visible before publish
  q.publish();
  EXPECT_EQ(q.published().size(), 2u);
  q.label(Vec3::Zero(), "hi", {}, "test");
  EXPECT_EQ(q.published().size(), 2u);  // pending items do not leak into the visible frame
  q.publish();
  const DebugFrame f = q.published();
  ASSERT_EQ(f.labels.size(), 1u);
  EXPECT_EQ(f.labels[0].text, "hi");
  EXPECT_TRUE(f.lines.empty());
}

}  // namespace
}  // namespace tako
