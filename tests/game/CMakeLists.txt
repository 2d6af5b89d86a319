tako_add_test(game
  SOURCES GameOptionsTest.cpp StepPacerTest.cpp FreeFlightTest.cpp GameLoopTest.cpp KiteLooksTest.cpp MatchModeTest.cpp
  LIBS tako_game_lib SDL2::SDL2)
# The game's threads for ThreadSanitizer (./tako test --tsan): the simulation thread, one
# servo thread per player and the reader, GL-free. SimRunner.cpp is compiled in directly
# so this executable needs neither the renderer nor the UI (tako_game_lib links both).
tako_add_test(game_threads
  SOURCES RunnerThreadsTest.cpp ${PROJECT_SOURCE_DIR}/game/SimRunner.cpp
  LIBS tako::assets tako::sim tako::haptics Threads::Threads)
target_include_directories(tako_game_threads_tests PRIVATE ${PROJECT_SOURCE_DIR}/game)
