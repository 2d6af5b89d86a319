#pragma once
// The reference the wind solver is measured against: Jos Stam's stable fluids as in
// his published code ("Real-Time Fluid Dynamics for Games", GDC 2003, solver.c),
// in 3D — a collocated (N+2)³ grid, implicit diffusion and the pressure Poisson
// equation each solved by 20 Gauss–Seidel sweeps, projection before and after
// advection. Only the boundary is adapted to wind, as the paper does (§4.1): the
// upwind plane x = 0 is forced to the inflow, the downwind plane copies its
// neighbour (open), the other walls are Stam's (normal component mirrored).
// Lives in the benchmark, never in the engine.

#include <cstddef>
#include <vector>

namespace tako::bench {

class StamReference {
 public:
  /// n cells per side of a cube of side sizeM (m); the inflow at x = 0 follows a log
  /// law (reference height and roughness in m) scaled by setInflow().
  StamReference(int n, double sizeM, double viscosityM2ps, double referenceHeightM, double roughnessM);
  /// The inflow velocity (m/s, world X, Y, Z) at the reference height for the next steps.
  void setInflow(double uxMps, double uyMps, double uzMps);
  struct Residual {
    double beforeRms = 0.0;  ///< RMS central-difference divergence (1/s) before the final projection
    double afterRms = 0.0;   ///< … and after it
    double poissonRelative = 0.0;  ///< ‖div − A p‖ / ‖div‖ of his Poisson system after the final projection's sweeps
  };
  /// One velocity step (Stam's vel_step); fills `residual` when given (not timed).
  void step(double dtS, Residual* residual = nullptr);
  double checksum() const;
  /// Gauss–Seidel sweeps of the projections (Stam's 20 by default); for measuring
  /// what his method needs to reach a given residual.
  void setProjectionSweeps(int sweeps) { m_projectionSweeps = sweeps; }

 private:
  std::size_t at(int i, int j, int k) const { return static_cast<std::size_t>(i + (m_n + 2) * (j + (m_n + 2) * k)); }
  void setBoundary(int b, std::vector<double>& x) const;
  void linSolve(int b, std::vector<double>& x, const std::vector<double>& x0, double a, double c, int sweeps) const;
  void diffuse(int b, std::vector<double>& x, const std::vector<double>& x0, double dtS) const;
  void advect(int b, std::vector<double>& d, const std::vector<double>& d0, const std::vector<double>& u,
              const std::vector<double>& v, const std::vector<double>& w, double dtS) const;
  void project(std::vector<double>& p, std::vector<double>& div, double* poissonRelative = nullptr);
  double divergenceRms() const;

  int m_n;
  int m_projectionSweeps = 20;
  double m_hM, m_viscosity;
  double m_inflow[3] = {0.0, 0.0, 0.0};
  std::vector<double> m_profile;  // log-law factor per row j
  std::vector<double> m_u, m_v, m_w, m_u0, m_v0, m_w0;
};

}  // namespace tako::bench
