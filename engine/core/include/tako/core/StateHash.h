#pragma once
/// core/StateHash: a 64-bit hash of simulation state for determinism checks
/// (FNV-1a over canonical bytes). -0.0 hashes as +0.0 and every NaN as one NaN, so
/// the hash depends on values, not on their bit-level accidents.

#include "tako/core/Math.h"

#include <cstdint>
#include <string>
#include <string_view>

namespace tako {

class StateHash {
 public:
  void add(double value);
  void add(float value) { add(static_cast<double>(value)); }
  void add(std::uint64_t value);
  void add(std::int64_t value) { add(static_cast<std::uint64_t>(value)); }
  void add(int value) { add(static_cast<std::uint64_t>(static_cast<std::int64_t>(value))); }
  void add(bool value) { add(static_cast<std::uint64_t>(value ? 1 : 0)); }
  void add(const Vec3& v) { add(v.x()); add(v.y()); add(v.z()); }
  void add(const Quat& q) { add(q.w()); add(q.x()); add(q.y()); add(q.z()); }
  void add(std::string_view text);
  void addBytes(const void* data, std::size_t size);

  std::uint64_t value() const { return m_hash; }
  /// 16 lower-case hex digits.
  std::string hex() const;
  static std::string toHex(std::uint64_t value);

 private:
  std::uint64_t m_hash = 0xcbf29ce484222325ull;
};

}  // namespace tako
