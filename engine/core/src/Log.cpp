#include "tako/core/Log.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace tako::log {
namespace {

Level levelFromEnvironment() {
  const char* env = std::getenv("TAKO_LOG");
  if (env == nullptr) return Level::Warn;
  if (std::strcmp(env, "error") == 0) return Level::Error;
  if (std::strcmp(env, "info") == 0) return Level::Info;
  if (std::strcmp(env, "debug") == 0) return Level::Debug;
  return Level::Warn;
}

std::atomic<int>& currentLevel() {
  static std::atomic<int> level{static_cast<int>(levelFromEnvironment())};
  return level;
}

struct SinkState {
  std::mutex mutex;
  std::function<void(Level, std::string_view)> sink;
};

SinkState& sinkState() {
  static SinkState state;
  return state;
}

const char* levelName(Level level) {
  switch (level) {
    case Level::Error: return "error";
    case Level::Warn: return "warn";
    case Level::Info: return "info";
    case Level::Debug: return "debug";
  }
  return "?";
}

}  // namespace

bool enabled(Level level) { return static_cast<int>(level) <= currentLevel().load(std::memory_order_relaxed); }

void setLevel(Level level) { currentLevel().store(static_cast<int>(level), std::memory_order_relaxed); }

void setSink(std::function<void(Level, std::string_view)> sink) {
  std::lock_guard lock(sinkState().mutex);
  sinkState().sink = std::move(sink);
}

void write(Level level, std::string_view message) {
  SinkState& state = sinkState();
  std::lock_guard lock(state.mutex);
  if (state.sink) {
    state.sink(level, message);
    return;
  }
  std::fprintf(stderr, "tako %s: %.*s\n", levelName(level), static_cast<int>(message.size()), message.data());
}

}  // namespace tako::log
