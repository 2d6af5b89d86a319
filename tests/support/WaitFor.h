#pragma once
// Waiting for another thread in a test: polls a condition every millisecond. The bound only
// ends a broken test (under a sanitizer on a loaded machine a step costs ten times its
// usual time); no test asserts how long anything took.

#include <chrono>
#include <thread>

namespace tako::test {

/// How long waitFor polls before it gives up (ms): far beyond any wait a working test has.
inline constexpr int kWaitBoundMs = 60000;

/// Polls `done()` every millisecond; true as soon as it holds, false after kWaitBoundMs.
template <class Done>
bool waitFor(Done done) {
  for (int i = 0; i < kWaitBoundMs; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

}  // namespace tako::test
