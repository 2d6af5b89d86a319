# core: math types, units, errors, logging, clock, RNG, hashing, profiling,
# JSON reading helpers and the debug-draw queue. Uses no other module.
tako_add_module(core
  SOURCES
    src/Error.cpp
    src/Log.cpp
    src/Rng.cpp
    src/StateHash.cpp
    src/Profile.cpp
    src/Json.cpp
    src/DebugDraw.cpp
    src/Paths.cpp
    src/Heightfield.cpp
  LIBS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(tako_core PRIVATE TAKO_DEFAULT_CONTENT_DIR="${PROJECT_SOURCE_DIR}/content")
