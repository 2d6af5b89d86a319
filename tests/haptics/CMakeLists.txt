tako_add_test(haptics
  SOURCES ExchangeTest.cpp MappingTest.cpp SafetyTest.cpp ServoLoopTest.cpp OscTest.cpp ReplayTest.cpp ControllerTest.cpp MouseKeyboardTest.cpp ConfigTest.cpp HapticSimProgramTest.cpp DeviceThreadsTest.cpp
  LIBS tako::haptics tako_haptic_sim SDL2::SDL2
  # No display is needed (only the controller subsystems are initialised); keep SDL off X11 anyway.
  ENVIRONMENT SDL_VIDEODRIVER=offscreen SDL_AUDIODRIVER=dummy)
# The OSC test also runs the tako-haptic-sim program itself.
add_dependencies(tako_haptics_tests tako-haptic-sim)
target_compile_definitions(tako_haptics_tests PRIVATE TAKO_HAPTIC_SIM_EXE="$<TARGET_FILE:tako-haptic-sim>")
