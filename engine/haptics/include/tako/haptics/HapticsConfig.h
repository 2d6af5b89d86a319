#pragma once
/// haptics/HapticsConfig: the haptics settings file (JSON). Every field is optional
/// and defaults to the member defaults of the definition structs, one to one:
///   { "servo":   { "rate_hz", "max_hand_speed_mps", "spin_s", "realtime_priority" },
///     "mapping": { "scale", "origin_m": [x, y, z], "axes": [i, j, k], "signs": [±1, ±1, ±1] },
///     "shaping": { "beta_f", "max_force_n", "ramp_slope_n_per_s", "low_pass_tau_s", "watchdog_s" },
///     "osc":     { "port", "silence_timeout_s", "max_packets_per_tick", "max_discards_per_tick",
///                  "max_position_m", "max_speed_mps", "max_reel_rate_mps",
///                  "limits": { "workspace_radius_m", "max_force_n", "stiffness_n_per_m" } },
///     "controller": { "joystick_index", "full_stick_speed_mps", "deadzone", "workspace_radius_m",
///                     "max_reel_rate_mps", "max_force_n", "rumble_full_scale_n", "rumble_refresh_s" },
///     "mouse_keyboard": { "metres_per_pixel", "metres_per_wheel_click", "workspace_radius_m",
///                         "reel_rate_mps", "max_force_n" } }

#include "tako/core/Result.h"
#include "tako/haptics/ControllerDevice.h"
#include "tako/haptics/MouseKeyboardDevice.h"
#include "tako/haptics/OscDevice.h"
#include "tako/haptics/ServoLoop.h"

#include <filesystem>
#include <string>

namespace tako::haptics {

/// Everything the haptics file sets.
struct HapticsConfig {
  ServoDef servo;                   ///< "servo", with "mapping" and "shaping" at the top level
  OscDeviceDef osc;                 ///< "osc"
  ControllerDef controller;         ///< "controller"
  MouseKeyboardDef mouseKeyboard;   ///< "mouse_keyboard"
};

/// Reads a haptics file; errors name the file and the field.
Result<HapticsConfig> readHapticsConfig(const std::filesystem::path& path);
/// The same from text (`label` names it in errors).
Result<HapticsConfig> readHapticsConfigText(const std::string& text, const std::string& label);

}  // namespace tako::haptics
