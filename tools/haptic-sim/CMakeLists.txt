# tako-haptic-sim: a device played over OSC (spring-held hand or scripted motion).
# Its library is shared with the haptics tests and the haptics bench.
add_library(tako_haptic_sim STATIC HapticSim.cpp)
target_include_directories(tako_haptic_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tako_haptic_sim PUBLIC tako::haptics)
tako_set_flags(tako_haptic_sim)

tako_add_tool(tako-haptic-sim SOURCES main.cpp LIBS tako_haptic_sim)
