# haptics: the device interface and its backends (OSC, game controllers, mouse and
# keyboard, script and replay), the 1 kHz servo thread, workspace mapping, force
# shaping and safety. Uses core only; SDL2 and liblo stay inside this module.
tako_add_module(haptics
  SOURCES
    src/Mapping.cpp
    src/ForceShaper.cpp
    src/ServoLoop.cpp
    src/ScriptedDevice.cpp
    src/OscSocket.cpp
    src/OscDevice.cpp
    src/Replay.cpp
    src/ControllerDevice.cpp
    src/MouseKeyboardDevice.cpp
    src/HapticsConfig.cpp
  MODULES core
  LIBS Threads::Threads
  PRIVATE_LIBS PkgConfig::LIBLO SDL2::SDL2)
