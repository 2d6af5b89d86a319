#pragma once
/// core/Units: physical constants used across modules (SI).

namespace tako::units {

/// Standard gravity (m/s^2). The original simulator used 9.8.
inline constexpr double kGravity = 9.81;
/// Air density near sea level at about 15 °C (kg/m^3). The original used 1.21.
inline constexpr double kAirDensity = 1.225;
/// Kinematic viscosity of air at about 15 °C (m^2/s).
inline constexpr double kAirKinematicViscosity = 1.5e-5;

}  // namespace tako::units
