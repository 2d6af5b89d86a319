#pragma once
/// core/Heightfield: the terrain as a regular grid of ground heights. It is plain
/// data shared by the modules that need the ground: fluid (solid cells), physics
/// (the Bullet heightfield it collides with) and render (the mesh it draws), so all
/// three see the same ground. World frame: +Y up; the grid lies in the X–Z plane.

#include "tako/core/Math.h"

#include <cstddef>
#include <vector>

namespace tako {

class Heightfield {
 public:
  Heightfield() = default;
  /// A grid of countX × countZ samples spaced `spacingM` apart, the first sample at
  /// (originX, originZ). heightsM is row-major with x fastest: heightsM[iz * countX + ix].
  Heightfield(std::size_t countX, std::size_t countZ, double spacingM, double originXM, double originZM,
              std::vector<double> heightsM);
  /// A flat ground at height `heightM` covering [originX, originX + sizeX] × [originZ, originZ + sizeZ].
  static Heightfield flat(double originXM, double originZM, double sizeXM, double sizeZM, double spacingM,
                          double heightM = 0.0);

  std::size_t countX() const { return m_countX; }
  std::size_t countZ() const { return m_countZ; }
  double spacingM() const { return m_spacingM; }
  double originXM() const { return m_originXM; }
  double originZM() const { return m_originZM; }
  double sizeXM() const { return m_countX > 1 ? static_cast<double>(m_countX - 1) * m_spacingM : 0.0; }
  double sizeZM() const { return m_countZ > 1 ? static_cast<double>(m_countZ - 1) * m_spacingM : 0.0; }
  bool empty() const { return m_heightsM.empty(); }
  const std::vector<double>& heightsM() const { return m_heightsM; }

  /// The sample at grid index (ix, iz) (m).
  double sample(std::size_t ix, std::size_t iz) const { return m_heightsM[iz * m_countX + ix]; }
  /// Ground height (m) at world (x, z), bilinear between samples, clamped to the grid's edge outside it.
  double heightAt(double xM, double zM) const;
  /// Upward unit normal of the ground at world (x, z) (central differences).
  Vec3 normalAt(double xM, double zM) const;
  /// Lowest and highest sample (m).
  double minHeightM() const;
  double maxHeightM() const;

 private:
  std::size_t m_countX = 0, m_countZ = 0;
  double m_spacingM = 1.0;
  double m_originXM = 0.0, m_originZM = 0.0;
  std::vector<double> m_heightsM;
};

}  // namespace tako
