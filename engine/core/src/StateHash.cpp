#include "tako/core/StateHash.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace tako {

void StateHash::addBytes(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    m_hash ^= bytes[i];
    m_hash *= 0x100000001b3ull;
  }
}

void StateHash::add(std::uint64_t value) {
  unsigned char bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<unsigned char>(value >> (8 * i));  // little-endian, always
  addBytes(bytes, sizeof bytes);
}

void StateHash::add(double value) {
  if (value == 0.0) value = 0.0;  // folds -0.0 into +0.0
  if (std::isnan(value)) value = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  add(bits);
}

void StateHash::add(std::string_view text) {
  add(static_cast<std::uint64_t>(text.size()));
  addBytes(text.data(), text.size());
}

std::string StateHash::toHex(std::uint64_t value) {
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i) {
    out[static_cast<std::size_t>(i)] = digits[value & 0xF];
    value >>= 4;
  }
  return out;
}

std::string StateHash::hex() const { return toHex(m_hash); }

}  // namespace tako
