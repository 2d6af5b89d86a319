# Robustness tests: a fast slice of the stress matrix, a shortened long run, the
# windless drop (tools/stress holds the cases; docs/robustness.md the bounds).
tako_add_test(robust
  SOURCES StressSliceTest.cpp LongRunTest.cpp
          ${PROJECT_SOURCE_DIR}/tools/stress/StressCase.cpp ${PROJECT_SOURCE_DIR}/tools/stress/LongRun.cpp
  LIBS tako::assets tako::sim)
target_include_directories(tako_robust_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/stress)
