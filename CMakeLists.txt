cmake_minimum_required(VERSION 3.13.4)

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

# Version and git revision for the screen header.
deal_ii_query_git_information(PERIDEAL)
if("${PERIDEAL_GIT_SHORTREV}" STREQUAL "")
  set(PERIDEAL_GIT_SHORTREV "unknown")
endif()
configure_file(${CMAKE_SOURCE_DIR}/include/perideal/version.h.in
               ${CMAKE_BINARY_DIR}/include/perideal/version.h)

file(GLOB_RECURSE PERIDEAL_LIBRARY_SOURCES
  ${CMAKE_SOURCE_DIR}/source/*/*.cc)

add_library(perideal_lib STATIC ${PERIDEAL_LIBRARY_SOURCES})
target_include_directories(perideal_lib PUBLIC
  ${CMAKE_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/include)
target_link_libraries(perideal_lib Eigen3::Eigen)
deal_ii_setup_target(perideal_lib)

add_executable(perideal ${CMAKE_SOURCE_DIR}/source/main.cc)
deal_ii_setup_target(perideal)
target_link_libraries(perideal perideal_lib)

enable_testing()
add_subdirectory(tests)
add_subdirectory(benchmarks)
