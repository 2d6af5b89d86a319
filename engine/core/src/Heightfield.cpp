#include "tako/core/Heightfield.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tako {

Heightfield::Heightfield(std::size_t countX, std::size_t countZ, double spacingM, double originXM, double originZM,
                         std::vector<double> heightsM)
    : m_countX(countX), m_countZ(countZ), m_spacingM(spacingM), m_originXM(originXM), m_originZM(originZM),
      m_heightsM(std::move(heightsM)) {
  assert(countX >= 2 && countZ >= 2 && spacingM > 0.0);
  assert(m_heightsM.size() == countX * countZ);
}

Heightfield Heightfield::flat(double originXM, double originZM, double sizeXM, double sizeZM, double spacingM,
                              double heightM) {
  const auto nx = static_cast<std::size_t>(std::ceil(sizeXM / spacingM)) + 1;
  const auto nz = static_cast<std::size_t>(std::ceil(sizeZM / spacingM)) + 1;
  return Heightfield(std::max<std::size_t>(nx, 2), std::max<std::size_t>(nz, 2), spacingM, originXM, originZM,
                     std::vector<double>(std::max<std::size_t>(nx, 2) * std::max<std::size_t>(nz, 2), heightM));
}

double Heightfield::heightAt(double xM, double zM) const {
  if (m_heightsM.empty()) return 0.0;
  // Grid coordinates, clamped so that outside the grid the edge height continues.
  const double gx = clamp((xM - m_originXM) / m_spacingM, 0.0, static_cast<double>(m_countX - 1));
  const double gz = clamp((zM - m_originZM) / m_spacingM, 0.0, static_cast<double>(m_countZ - 1));
  const auto ix = std::min(static_cast<std::size_t>(gx), m_countX - 2);
  const auto iz = std::min(static_cast<std::size_t>(gz), m_countZ - 2);
  const double fx = gx - static_cast<double>(ix), fz = gz - static_cast<double>(iz);
  const double h00 = sample(ix, iz), h10 = sample(ix + 1, iz);
  const double h01 = sample(ix, iz + 1), h11 = sample(ix + 1, iz + 1);
  return lerp(lerp(h00, h10, fx), lerp(h01, h11, fx), fz);
}

Vec3 Heightfield::normalAt(double xM, double zM) const {
  const double e = 0.5 * m_spacingM;
  const double dhdx = (heightAt(xM + e, zM) - heightAt(xM - e, zM)) / (2 * e);
  const double dhdz = (heightAt(xM, zM + e) - heightAt(xM, zM - e)) / (2 * e);
  return Vec3(-dhdx, 1.0, -dhdz).normalized();
}

double Heightfield::minHeightM() const {
  return m_heightsM.empty() ? 0.0 : *std::min_element(m_heightsM.begin(), m_heightsM.end());
}

double Heightfield::maxHeightM() const {
  return m_heightsM.empty() ? 0.0 : *std::max_element(m_heightsM.begin(), m_heightsM.end());
}

}  // namespace tako
