# Tests across subsystems that only the game composes (e.g. a haptic device flying a kite).
tako_add_test(integration
  SOURCES HapticFlightTest.cpp
  LIBS tako::assets tako::sim tako::haptics tako_haptic_sim)
