#pragma once
/// core/Log: levelled, thread-safe logging to stderr (or a sink set by the program).
/// The level comes from the TAKO_LOG environment variable (error|warn|info|debug),
/// default "warn", so headless runs keep stdout clean for their JSON.

#include <functional>
#include <sstream>
#include <string>
#include <string_view>

namespace tako::log {

enum class Level { Error = 0, Warn = 1, Info = 2, Debug = 3 };

/// Writes one message if `level` is enabled.
void write(Level level, std::string_view message);
/// True when messages at `level` are written.
bool enabled(Level level);
/// Sets the most verbose level written.
void setLevel(Level level);
/// Replaces the sink (default: stderr). Pass nullptr to restore the default.
void setSink(std::function<void(Level, std::string_view)> sink);

/// Concatenates its arguments with operator<< (no format strings to get wrong).
template <class... Args>
std::string cat(const Args&... args) {
  std::ostringstream out;
  (out << ... << args);
  return out.str();
}

template <class... Args> void error(const Args&... a) { if (enabled(Level::Error)) write(Level::Error, cat(a...)); }
template <class... Args> void warn(const Args&... a) { if (enabled(Level::Warn)) write(Level::Warn, cat(a...)); }
template <class... Args> void info(const Args&... a) { if (enabled(Level::Info)) write(Level::Info, cat(a...)); }
template <class... Args> void debug(const Args&... a) { if (enabled(Level::Debug)) write(Level::Debug, cat(a...)); }

}  // namespace tako::log
