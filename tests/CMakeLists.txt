include(GoogleTest)
# One folder per engine module (tests/<module>/), plus tests of the programs.
foreach(module IN LISTS TAKO_MODULE_ORDER ITEMS tools game scenarios integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
# Robustness (issue 11): the stress slice and long run; the fuzz targets' replay tests.
foreach(extra robust fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${extra}/CMakeLists.txt)
    add_subdirectory(${extra})
  endif()
endforeach()
