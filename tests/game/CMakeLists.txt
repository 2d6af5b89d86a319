tako_add_test(game
  SOURCES GameOptionsTest.cpp StepPacerTest.cpp FreeFlightTest.cpp GameLoopTest.cpp KiteLooksTest.cpp MatchModeTest.cpp
  LIBS tako_game_lib SDL2::SDL2)
