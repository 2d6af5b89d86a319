#pragma once
/// core/DebugDraw: a queue of plain lines, arrows and labels (world frame, metres)
/// that any module may fill and the renderer draws. Producers write into the
/// current frame; publish() makes it the frame readers see. Items carry a channel
/// name ("aero.forces", "fluid.wind", …) so overlays can be toggled by name.

#include "tako/core/Math.h"

#include <mutex>
#include <string>
#include <vector>

namespace tako {

/// Linear RGBA colour, components in [0, 1].
struct Color {
  float r = 1, g = 1, b = 1, a = 1;
};

struct DebugLine {
  Vec3 from, to;  ///< world frame (m)
  Color color;
  std::string channel;
};

struct DebugArrow {
  Vec3 origin;  ///< world frame (m)
  Vec3 vector;  ///< world frame, drawn length (m)
  Color color;
  std::string channel;
};

struct DebugLabel {
  Vec3 position;  ///< world frame (m)
  std::string text;
  Color color;
  std::string channel;
};

/// One published frame of debug geometry.
struct DebugFrame {
  std::vector<DebugLine> lines;
  std::vector<DebugArrow> arrows;
  std::vector<DebugLabel> labels;
  std::size_t size() const { return lines.size() + arrows.size() + labels.size(); }
};

class DebugDrawQueue {
 public:
  void line(const Vec3& from, const Vec3& to, Color color, std::string channel);
  void arrow(const Vec3& origin, const Vec3& vector, Color color, std::string channel);
  void label(const Vec3& position, std::string text, Color color, std::string channel);

  /// Makes everything written since the last publish() the visible frame and starts an empty one.
  void publish();
  /// A copy of the last published frame (safe from any thread).
  DebugFrame published() const;

 private:
  mutable std::mutex m_mutex;
  DebugFrame m_pending;
  DebugFrame m_published;
};

}  // namespace tako
