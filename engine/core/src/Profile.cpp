#include "tako/core/Profile.h"

#include <cstring>
#include <deque>
#include <mutex>

namespace tako::profile {
namespace {

struct Registry {
  std::mutex mutex;
  std::deque<Site> sites;  // deque: sites never move once created
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

Site& site(const char* name) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  for (Site& s : r.sites)
    if (std::strcmp(s.name, name) == 0) return s;
  Site& s = r.sites.emplace_back();
  s.name = name;
  return s;
}

std::vector<Entry> snapshot() {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  std::vector<Entry> out;
  out.reserve(r.sites.size());
  for (const Site& s : r.sites) {
    Entry e;
    e.name = s.name;
    e.calls = s.calls.load(std::memory_order_relaxed);
    e.totalS = static_cast<double>(s.nanoseconds.load(std::memory_order_relaxed)) * 1e-9;
    out.push_back(std::move(e));
  }
  return out;
}

void reset() {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  for (Site& s : r.sites) {
    s.calls.store(0, std::memory_order_relaxed);
    s.nanoseconds.store(0, std::memory_order_relaxed);
  }
}

}  // namespace tako::profile
