#pragma once
/// haptics: the flyer's hand. Owns the device interface and every backend (OSC over
/// UDP, SDL2 game controllers, mouse and keyboard, script and replay), the 1 kHz
/// servo thread, the workspace mapping with its clutch, and force shaping and
/// safety (MODEL.md §4.2: the device renders β_F × the string tension at the hand).
/// It must not know the simulation: the game wires the two through HandExchange
/// (Exchange.h), plain structs passed lock-free in both directions.

#include "tako/haptics/ControllerDevice.h"
#include "tako/haptics/Device.h"
#include "tako/haptics/Exchange.h"
#include "tako/haptics/ForceShaper.h"
#include "tako/haptics/HapticsConfig.h"
#include "tako/haptics/Mapping.h"
#include "tako/haptics/MouseKeyboardDevice.h"
#include "tako/haptics/OscDevice.h"
#include "tako/haptics/OscProtocol.h"
#include "tako/haptics/OscSocket.h"
#include "tako/haptics/Replay.h"
#include "tako/haptics/ScriptedDevice.h"
#include "tako/haptics/ServoLoop.h"
