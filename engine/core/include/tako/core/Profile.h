#pragma once
/// core/Profile: named profiling scopes. `TAKO_PROFILE_SCOPE("aero")` adds the
/// time spent in the enclosing block to a per-name total (calls and nanoseconds),
/// from any thread, lock-free on the hot path. Profiling never changes results.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace tako::profile {

/// One named accumulator. Created once per call site and never destroyed.
struct Site {
  const char* name;
  std::atomic<std::uint64_t> calls{0};
  std::atomic<std::uint64_t> nanoseconds{0};
};

/// Finds or creates the site for `name` (the same name from several places shares one).
Site& site(const char* name);

/// A copy of one site's totals.
struct Entry {
  std::string name;
  std::uint64_t calls = 0;
  double totalS = 0.0;
  double meanUs() const { return calls ? totalS * 1e6 / static_cast<double>(calls) : 0.0; }
};

/// All sites' totals, in the order the sites were first used.
std::vector<Entry> snapshot();
/// Sets every total to zero.
void reset();

class Scope {
 public:
  explicit Scope(Site& s) : m_site(s), m_start(std::chrono::steady_clock::now()) {}
  ~Scope() {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - m_start).count();
    m_site.calls.fetch_add(1, std::memory_order_relaxed);
    m_site.nanoseconds.fetch_add(static_cast<std::uint64_t>(ns), std::memory_order_relaxed);
  }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  Site& m_site;
  std::chrono::steady_clock::time_point m_start;
};

}  // namespace tako::profile

#define TAKO_PROFILE_CONCAT2(a, b) a##b
#define TAKO_PROFILE_CONCAT(a, b) TAKO_PROFILE_CONCAT2(a, b)
/// Times the enclosing block under `name` (a string literal).
#define TAKO_PROFILE_SCOPE(name)                                                          \
  static ::tako::profile::Site& TAKO_PROFILE_CONCAT(takoProfileSite_, __LINE__) =         \
      ::tako::profile::site(name);                                                        \
  ::tako::profile::Scope TAKO_PROFILE_CONCAT(takoProfileScope_, __LINE__)(                \
      TAKO_PROFILE_CONCAT(takoProfileSite_, __LINE__))
