# The fuzz targets (tools/fuzz) in the normal build: every committed corpus input and
# every crash input found so far replayed through the same loaders, and a short seeded
# mutation run per target. libFuzzer itself runs from `./tako fuzz` (clang).
set(TAKO_FUZZ_DIR ${PROJECT_SOURCE_DIR}/tools/fuzz)
tako_add_test(fuzz
  SOURCES ReplayTest.cpp
          ${TAKO_FUZZ_DIR}/FuzzSupport.cpp ${TAKO_FUZZ_DIR}/ContentTarget.cpp ${TAKO_FUZZ_DIR}/CoefficientTarget.cpp
          ${TAKO_FUZZ_DIR}/HeightmapTarget.cpp ${TAKO_FUZZ_DIR}/OscTarget.cpp ${TAKO_FUZZ_DIR}/MeshTarget.cpp
  LIBS tako::assets tako::haptics)
target_include_directories(tako_fuzz_tests PRIVATE ${TAKO_FUZZ_DIR})
