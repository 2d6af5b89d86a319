#pragma once
/// haptics/OscProtocol: the OSC address space between Tako and a device bridge
/// (docs/osc-protocol.md is the full description). Device frame, SI units.

namespace tako::haptics::osc {

/// bridge → Tako, every device sample (100–1000 Hz; 1 kHz for force devices):
/// i sequence (increasing), f f f position (m), f f f velocity (m/s), i buttons (bits), f reel rate (m/s).
inline constexpr const char* kStatePath = "/tako/device/state";
inline constexpr const char* kStateTypes = "iffffffif";
/// bridge → Tako, once on connect (and again after a restart): f workspace radius (m),
/// f maximum force (N), f nominal stiffness (N/m).
inline constexpr const char* kHelloPath = "/tako/device/hello";
inline constexpr const char* kHelloTypes = "fff";
/// bridge → Tako, when it stops: no arguments.
inline constexpr const char* kByePath = "/tako/device/bye";
inline constexpr const char* kByeTypes = "";
/// Tako → bridge, every servo tick (1 kHz) while the bridge is connected:
/// i sequence of the latest state used (echo), f f f force (N).
inline constexpr const char* kForcePath = "/tako/device/force";
inline constexpr const char* kForceTypes = "ifff";

}  // namespace tako::haptics::osc
