# The game: tako-game (free flight, HUD, menus, headless capture). The library holds
# everything but main() so the game's tests drive the same code.
add_library(tako_game_lib STATIC GameOptions.cpp FreeFlight.cpp SimRunner.cpp MatchMode.cpp Game.cpp KiteLooks.cpp)
target_include_directories(tako_game_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tako_game_lib PUBLIC tako::render tako::debug tako::haptics tako::assets tako::sim SDL2::SDL2 Threads::Threads)
tako_set_flags(tako_game_lib)
tako_add_tool(tako-game SOURCES main.cpp LIBS tako_game_lib)
