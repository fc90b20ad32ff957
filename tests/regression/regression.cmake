# Regression tests of the shipped scenes (see regression/README.md): every
# folder regression/references/NAME holds the tables of prm/NAME.prm as the
# code computed them before the restructure; the test runs the scene and
# compares. Meant to be include()d from tests/CMakeLists.txt:
#   include(${CMAKE_CURRENT_SOURCE_DIR}/regression/regression.cmake)
file(GLOB _regression_entries
  RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/regression/references
  ${CMAKE_CURRENT_SOURCE_DIR}/regression/references/*)
list(SORT _regression_entries)
foreach(_name ${_regression_entries})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regression/references/${_name})
    add_test(NAME regression/${_name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/check.sh
              $<TARGET_FILE:perideal> ${_name} ${CMAKE_SOURCE_DIR}/prm
              ${CMAKE_CURRENT_SOURCE_DIR}/regression/references
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endforeach()
