# Tests of tako-regress and tako-design, run as a user runs them, plus their support
# library; and the fast subset of the regression suite itself (so CI runs it).
include(GoogleTest)
tako_add_test(regress SOURCES SupportTest.cpp RegressToolTest.cpp DesignToolTest.cpp BudgetToolTest.cpp LIBS tako_regress_support tako_design_analysis tako::core)
target_compile_definitions(tako_regress_tests PRIVATE
  TAKO_REGRESS_EXE="$<TARGET_FILE:tako-regress>" TAKO_DESIGN_EXE="$<TARGET_FILE:tako-design>"
  TAKO_BUDGET_EXE="$<TARGET_FILE:tako-budget>")
add_dependencies(tako_regress_tests tako-regress tako-design tako-budget)

# The fast subset: the four cheapest scenarios that still fly a kite (about 25 s of
# CPU on this machine), each run twice against tests/golden. The whole suite is
# `./tako regress`.
add_test(NAME regress.fast-subset
         COMMAND tako-regress --filter calm-field,no-wind,pull-to-climb,steady-flight -j 2)
set_tests_properties(regress.fast-subset PROPERTIES LABELS regress
                     ENVIRONMENT "TAKO_CONTENT_DIR=${PROJECT_SOURCE_DIR}/content")
