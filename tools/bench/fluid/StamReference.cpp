#include "StamReference.h"

#include <cmath>
#include <utility>

namespace tako::bench {

namespace {
constexpr int kGaussSeidelIterations = 20;  // as in Stam's solver.c
}

StamReference::StamReference(int n, double sizeM, double viscosityM2ps, double referenceHeightM, double roughnessM)
    : m_n(n), m_hM(sizeM / n), m_viscosity(viscosityM2ps) {
  const std::size_t size = static_cast<std::size_t>((n + 2) * (n + 2) * (n + 2));
  for (auto* f : {&m_u, &m_v, &m_w, &m_u0, &m_v0, &m_w0}) f->assign(size, 0.0);
  m_profile.assign(static_cast<std::size_t>(n + 2), 0.0);
  for (int j = 1; j <= n; ++j) {
    const double h = (j - 0.5) * m_hM;
    m_profile[static_cast<std::size_t>(j)] = std::log((h + roughnessM) / roughnessM) / std::log((referenceHeightM + roughnessM) / roughnessM);
  }
}

void StamReference::setInflow(double uxMps, double uyMps, double uzMps) {
  m_inflow[0] = uxMps;
  m_inflow[1] = uyMps;
  m_inflow[2] = uzMps;
}

void StamReference::setBoundary(int b, std::vector<double>& x) const {
  const int n = m_n;
  // Stam's set_bnd, with the wind's inflow at x = 0 and an open outflow at x = N + 1.
  for (int j = 1; j <= n; ++j)
    for (int k = 1; k <= n; ++k) {
      x[at(0, j, k)] = b >= 1 ? m_inflow[b - 1] * m_profile[static_cast<std::size_t>(j)] : x[at(1, j, k)];
      x[at(n + 1, j, k)] = x[at(n, j, k)];
    }
  for (int i = 0; i <= n + 1; ++i)
    for (int k = 1; k <= n; ++k) {
      x[at(i, 0, k)] = b == 2 ? -x[at(i, 1, k)] : x[at(i, 1, k)];
      x[at(i, n + 1, k)] = b == 2 ? -x[at(i, n, k)] : x[at(i, n, k)];
    }
  for (int i = 0; i <= n + 1; ++i)
    for (int j = 0; j <= n + 1; ++j) {
      x[at(i, j, 0)] = b == 3 ? -x[at(i, j, 1)] : x[at(i, j, 1)];
      x[at(i, j, n + 1)] = b == 3 ? -x[at(i, j, n)] : x[at(i, j, n)];
    }
}

void StamReference::linSolve(int b, std::vector<double>& x, const std::vector<double>& x0, double a, double c, int sweeps) const {
  const int n = m_n;
  const std::size_t sy = static_cast<std::size_t>(n + 2), sz = sy * sy;
  for (int it = 0; it < sweeps; ++it) {
    for (int k = 1; k <= n; ++k)
      for (int j = 1; j <= n; ++j)
        for (int i = 1; i <= n; ++i) {
          const std::size_t q = at(i, j, k);
          x[q] = (x0[q] + a * (x[q - 1] + x[q + 1] + x[q - sy] + x[q + sy] + x[q - sz] + x[q + sz])) / c;
        }
    setBoundary(b, x);
  }
}

void StamReference::diffuse(int b, std::vector<double>& x, const std::vector<double>& x0, double dtS) const {
  const double a = dtS * m_viscosity / (m_hM * m_hM);
  linSolve(b, x, x0, a, 1.0 + 6.0 * a, kGaussSeidelIterations);
}

void StamReference::advect(int b, std::vector<double>& d, const std::vector<double>& d0, const std::vector<double>& u,
                           const std::vector<double>& v, const std::vector<double>& w, double dtS) const {
  const int n = m_n;
  const double dt0 = dtS / m_hM;
  for (int k = 1; k <= n; ++k)
    for (int j = 1; j <= n; ++j)
      for (int i = 1; i <= n; ++i) {
        const std::size_t q = at(i, j, k);
        double x = i - dt0 * u[q], y = j - dt0 * v[q], z = k - dt0 * w[q];
        x = std::fmin(std::fmax(x, 0.5), n + 0.5);
        y = std::fmin(std::fmax(y, 0.5), n + 0.5);
        z = std::fmin(std::fmax(z, 0.5), n + 0.5);
        const int i0 = static_cast<int>(x), j0 = static_cast<int>(y), k0 = static_cast<int>(z);
        const double s1 = x - i0, s0 = 1 - s1, t1 = y - j0, t0 = 1 - t1, r1 = z - k0, r0 = 1 - r1;
        d[q] = s0 * (t0 * (r0 * d0[at(i0, j0, k0)] + r1 * d0[at(i0, j0, k0 + 1)]) +
                     t1 * (r0 * d0[at(i0, j0 + 1, k0)] + r1 * d0[at(i0, j0 + 1, k0 + 1)])) +
               s1 * (t0 * (r0 * d0[at(i0 + 1, j0, k0)] + r1 * d0[at(i0 + 1, j0, k0 + 1)]) +
                     t1 * (r0 * d0[at(i0 + 1, j0 + 1, k0)] + r1 * d0[at(i0 + 1, j0 + 1, k0 + 1)]));
      }
  setBoundary(b, d);
}

void StamReference::project(std::vector<double>& p, std::vector<double>& div, double* poissonRelative) {
  const int n = m_n;
  const double h = m_hM;
  const std::size_t sy = static_cast<std::size_t>(n + 2), sz = sy * sy;
  for (int k = 1; k <= n; ++k)
    for (int j = 1; j <= n; ++j)
      for (int i = 1; i <= n; ++i) {
        const std::size_t q = at(i, j, k);
        div[q] = -0.5 * h * (m_u[q + 1] - m_u[q - 1] + m_v[q + sy] - m_v[q - sy] + m_w[q + sz] - m_w[q - sz]);
        p[q] = 0.0;
      }
  setBoundary(0, div);
  setBoundary(0, p);
  linSolve(0, p, div, 1.0, 6.0, m_projectionSweeps);
  if (poissonRelative != nullptr) {
    // The residual of the system his Gauss–Seidel sweeps solve: 6 p − Σ p_nb = div.
    double r2 = 0.0, b2 = 0.0;
    for (int k = 1; k <= n; ++k)
      for (int j = 1; j <= n; ++j)
        for (int i = 1; i <= n; ++i) {
          const std::size_t q = at(i, j, k);
          const double r = div[q] - (6.0 * p[q] - p[q - 1] - p[q + 1] - p[q - sy] - p[q + sy] - p[q - sz] - p[q + sz]);
          r2 += r * r;
          b2 += div[q] * div[q];
        }
    *poissonRelative = b2 > 0.0 ? std::sqrt(r2 / b2) : 0.0;
  }
  for (int k = 1; k <= n; ++k)
    for (int j = 1; j <= n; ++j)
      for (int i = 1; i <= n; ++i) {
        const std::size_t q = at(i, j, k);
        m_u[q] -= 0.5 * (p[q + 1] - p[q - 1]) / h;
        m_v[q] -= 0.5 * (p[q + sy] - p[q - sy]) / h;
        m_w[q] -= 0.5 * (p[q + sz] - p[q - sz]) / h;
      }
  setBoundary(1, m_u);
  setBoundary(2, m_v);
  setBoundary(3, m_w);
}

double StamReference::divergenceRms() const {
  const int n = m_n;
  const std::size_t sy = static_cast<std::size_t>(n + 2), sz = sy * sy;
  double sum = 0.0;
  for (int k = 1; k <= n; ++k)
    for (int j = 1; j <= n; ++j)
      for (int i = 1; i <= n; ++i) {
        const std::size_t q = at(i, j, k);
        const double d = 0.5 * (m_u[q + 1] - m_u[q - 1] + m_v[q + sy] - m_v[q - sy] + m_w[q + sz] - m_w[q - sz]) / m_hM;
        sum += d * d;
      }
  return std::sqrt(sum / (static_cast<double>(n) * n * n));
}

void StamReference::step(double dtS, Residual* residual) {
  // Stam's vel_step: diffuse, project, advect, project.
  std::swap(m_u0, m_u);
  std::swap(m_v0, m_v);
  std::swap(m_w0, m_w);
  diffuse(1, m_u, m_u0, dtS);
  diffuse(2, m_v, m_v0, dtS);
  diffuse(3, m_w, m_w0, dtS);
  project(m_u0, m_v0);
  std::swap(m_u0, m_u);
  std::swap(m_v0, m_v);
  std::swap(m_w0, m_w);
  advect(1, m_u, m_u0, m_u0, m_v0, m_w0, dtS);
  advect(2, m_v, m_v0, m_u0, m_v0, m_w0, dtS);
  advect(3, m_w, m_w0, m_u0, m_v0, m_w0, dtS);
  if (residual != nullptr) residual->beforeRms = divergenceRms();
  project(m_u0, m_v0, residual != nullptr ? &residual->poissonRelative : nullptr);
  if (residual != nullptr) residual->afterRms = divergenceRms();
}

double StamReference::checksum() const {
  double s = 0.0;
  for (double x : m_u) s += x;
  return s;
}

}  // namespace tako::bench
