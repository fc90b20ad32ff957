cmake_minimum_required(VERSION 3.14)

find_package(deal.II 9.4 REQUIRED
  HINTS ${DEAL_II_DIR} ../ ../../ $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(PeriDeal VERSION 0.1.0 LANGUAGES CXX)

# PeriDeal distributes the mesh with p4est, keeps distributed vectors in
# Trilinos and writes HDF5 fields: a deal.II without these cannot run it.
foreach(_feature MPI P4EST TRILINOS HDF5)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR
      "\nPeriDeal needs deal.II configured with ${_feature}, but the deal.II "
      "found at ${DEAL_II_PATH} was built without it (DEAL_II_WITH_${_feature} "
      "is OFF). Install Debian's libdeal.ii-dev (scripts/install-dependencies.sh) "
      "or point DEAL_II_DIR to a deal.II built with MPI, p4est, Trilinos and HDF5.\n")
  endif()
endforeach()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The git revision for the screen header and parameters.prm, written at
# every build of the executable (cmake/version.cmake) so that a binary
# names the commit it was built from. Only main.cc sees it: the library and
# the tests do not depend on it.
set(PERIDEAL_REVISION_HEADER ${CMAKE_BINARY_DIR}/generated/build_revision.h)
add_custom_target(perideal_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DINPUT=${CMAKE_SOURCE_DIR}/source/build_revision.h.in
          -DOUTPUT=${PERIDEAL_REVISION_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${PERIDEAL_REVISION_HEADER}
  COMMENT "Taking the git revision"
  VERBATIM)

# One static library per module, each compiled against an include tree
# that holds only the modules it may use, so that a forbidden include does
# not build. The graph (README, "Modules"): base at the bottom; geometry,
# materials, damage and time_integration on base; pd and fem on those (never
# on each other); coupling, where pd and fem meet; io on time_integration's
# region interface; app on all.
set(PERIDEAL_MODULES base geometry materials damage time_integration pd fem coupling io app)
set(PERIDEAL_DEPENDS_base "")
set(PERIDEAL_DEPENDS_geometry base)
set(PERIDEAL_DEPENDS_materials base)
set(PERIDEAL_DEPENDS_damage base)
set(PERIDEAL_DEPENDS_time_integration base)
set(PERIDEAL_DEPENDS_pd base geometry materials damage time_integration)
set(PERIDEAL_DEPENDS_fem base geometry materials time_integration)
set(PERIDEAL_DEPENDS_coupling base geometry materials damage time_integration pd fem)
set(PERIDEAL_DEPENDS_io base time_integration)
set(PERIDEAL_DEPENDS_app base geometry materials damage time_integration pd fem coupling io)

# Off by default so that binaries run on any x86-64 machine and give the
# same bits everywhere; on the build machine itself -O3 with its own vector
# units (and fused multiply-add, which changes the last bits) pays, see
# doc/performance.md.
option(PERIDEAL_NATIVE "Compile PeriDeal with -O3 -march=native" OFF)

foreach(_module ${PERIDEAL_MODULES})
  set(_view ${CMAKE_BINARY_DIR}/module_includes/${_module})
  file(REMOVE_RECURSE ${_view})
  file(MAKE_DIRECTORY ${_view}/perideal)
  foreach(_visible ${_module} ${PERIDEAL_DEPENDS_${_module}})
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/include/perideal/${_visible}
         ${_view}/perideal/${_visible} SYMBOLIC)
  endforeach()
  file(GLOB _sources ${CMAKE_SOURCE_DIR}/source/${_module}/*.cc)
  add_library(perideal_${_module} STATIC ${_sources})
  target_include_directories(perideal_${_module} PUBLIC ${_view})
  foreach(_dependency ${PERIDEAL_DEPENDS_${_module}})
    target_link_libraries(perideal_${_module} perideal_${_dependency})
  endforeach()
  target_link_libraries(perideal_${_module} Eigen3::Eigen)
  deal_ii_setup_target(perideal_${_module})
  if(PERIDEAL_NATIVE)
    target_compile_options(perideal_${_module} PRIVATE -O3 -march=native)
  endif()
endforeach()
target_compile_definitions(perideal_app PRIVATE
  PERIDEAL_VERSION="${PROJECT_VERSION}")

# Everything together, for the executable, tests and benchmarks.
add_library(perideal_lib INTERFACE)
target_link_libraries(perideal_lib INTERFACE perideal_app)

add_executable(perideal ${CMAKE_SOURCE_DIR}/source/main.cc)
deal_ii_setup_target(perideal)
target_link_libraries(perideal perideal_lib)
add_dependencies(perideal perideal_version)
target_include_directories(perideal PRIVATE ${CMAKE_BINARY_DIR}/generated)

enable_testing()
add_subdirectory(tests)
add_subdirectory(benchmarks)
