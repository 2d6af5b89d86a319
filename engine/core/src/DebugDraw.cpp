#include "tako/core/DebugDraw.h"

#include <utility>

namespace tako {

void DebugDrawQueue::line(const Vec3& from, const Vec3& to, Color color, std::string channel) {
  std::lock_guard lock(m_mutex);
  m_pending.lines.push_back({from, to, color, std::move(channel)});
}

void DebugDrawQueue::arrow(const Vec3& origin, const Vec3& vector, Color color, std::string channel) {
  std::lock_guard lock(m_mutex);
  m_pending.arrows.push_back({origin, vector, color, std::move(channel)});
}

void DebugDrawQueue::label(const Vec3& position, std::string text, Color color, std::string channel) {
  std::lock_guard lock(m_mutex);
  m_pending.labels.push_back({position, std::move(text), color, std::move(channel)});
}

void DebugDrawQueue::publish() {
  std::lock_guard lock(m_mutex);
  m_published = std::move(m_pending);
  m_pending = DebugFrame{};
}

DebugFrame DebugDrawQueue::published() const {
  std::lock_guard lock(m_mutex);
  return m_published;
}

}  // namespace tako
