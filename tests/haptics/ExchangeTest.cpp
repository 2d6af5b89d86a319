#include "tako/haptics/Exchange.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace tako::haptics {
namespace {

TEST(TripleBuffer, ReadsTheLatestValueAndReportsFreshness) {
  TripleBuffer<HandFeedback> buffer;
  HandFeedback out;
  EXPECT_FALSE(buffer.read(out));
  EXPECT_EQ(out.sequence, 0u);
  for (std::uint64_t s = 1; s <= 3; ++s) {
    HandFeedback f;
    f.sequence = s;
    f.tensionN = static_cast<double>(s);
    buffer.write(f);
  }
  EXPECT_TRUE(buffer.read(out));
  EXPECT_EQ(out.sequence, 3u);  // older values are overwritten, never queued
  EXPECT_FALSE(buffer.read(out));
  EXPECT_EQ(out.sequence, 3u);  // the last value stays readable
}

// A struct whose every field carries the same number: a torn read would mix two.
struct Wide {
  std::uint64_t values[32] = {};
};

TEST(TripleBuffer, NeverTearsUnderConcurrentWritesAndReads) {
  TripleBuffer<Wide> buffer;
  std::atomic<bool> done{false};
  constexpr std::uint64_t kWrites = 200000;
  std::thread writer([&] {
    for (std::uint64_t s = 1; s <= kWrites; ++s) {
      Wide w;
      for (auto& v : w.values) v = s;
      buffer.write(w);
    }
    done.store(true);
  });
  std::uint64_t last = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  Wide w;
  while (!done.load() || buffer.read(w)) {
    buffer.read(w);
    for (auto v : w.values) torn += v != w.values[0] ? 1 : 0;
    backwards += w.values[0] < last ? 1 : 0;
    last = w.values[0];
  }
  writer.join();
  buffer.read(w);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(w.values[0], kWrites);  // the final value is always delivered
}

TEST(HandExchange, CarriesBothDirections) {
  HandExchange exchange;
  HandCommand c;
  c.sequence = 7;
  c.targetWorldM = Vec3(1, 2, 3);
  exchange.publishCommand(c);
  HandFeedback f;
  f.sequence = 9;
  f.tensionN = 4.5;
  exchange.publishFeedback(f);
  HandCommand gotC;
  HandFeedback gotF;
  EXPECT_TRUE(exchange.latestCommand(gotC));
  EXPECT_TRUE(exchange.latestFeedback(gotF));
  EXPECT_EQ(gotC.sequence, 7u);
  EXPECT_EQ(gotC.targetWorldM, Vec3(1, 2, 3));
  EXPECT_EQ(gotF.sequence, 9u);
  EXPECT_EQ(gotF.tensionN, 4.5);
}

}  // namespace
}  // namespace tako::haptics
