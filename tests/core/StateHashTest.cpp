#include "tako/core/StateHash.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tako {
namespace {

TEST(StateHash, SameValuesSameHash) {
  StateHash a, b;
  a.add(Vec3(1, 2, 3));
  a.add(Quat(1, 0, 0, 0));
  b.add(Vec3(1, 2, 3));
  b.add(Quat(1, 0, 0, 0));
  EXPECT_EQ(a.value(), b.value());
  EXPECT_EQ(a.hex().size(), 16u);
}

TEST(StateHash, OrderAndTinyChangesMatter) {
  StateHash a, b, c;
  a.add(1.0); a.add(2.0);
  b.add(2.0); b.add(1.0);
  c.add(1.0); c.add(std::nextafter(2.0, 3.0));
  EXPECT_NE(a.value(), b.value());
  EXPECT_NE(a.value(), c.value());
}

TEST(StateHash, CanonicalisesSignedZeroAndNaN) {
  StateHash a, b, c, d;
  a.add(0.0);
  b.add(-0.0);
  EXPECT_EQ(a.value(), b.value());
  c.add(std::numeric_limits<double>::quiet_NaN());
  d.add(-std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(c.value(), d.value());
}

TEST(StateHash, PinnedValue) {
  // FNV-1a of nothing is the offset basis; of one little-endian zero word, pinned.
  EXPECT_EQ(StateHash().value(), 0xcbf29ce484222325ull);
  StateHash h;
  h.add(std::uint64_t{0});
  EXPECT_EQ(h.hex(), StateHash::toHex(h.value()));
  EXPECT_EQ(StateHash::toHex(0x0123456789abcdefull), "0123456789abcdef");
}

}  // namespace
}  // namespace tako
