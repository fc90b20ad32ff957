# deal.II-style tests: every NAME.cc with NAME.output (unit and application
# tests writing through deallog) is built and its output compared with
# numdiff; NAME.mpirun=2.output variants run on two processes.
set(TEST_LIBRARIES perideal_lib)
set(TEST_TARGET perideal)
deal_ii_pickup_tests()

# A test with a serial and an mpirun=2 variant builds one executable from
# both: run concurrently (ctest -j), one could start it while the other
# still links it ("Text file busy"). The pair shares a lock.
file(GLOB _parallel_outputs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*.mpirun=2.output)
foreach(_output ${_parallel_outputs})
  string(REPLACE ".mpirun=2.output" "" _name ${_output})
  foreach(_build release debug)
    if(TEST tests/${_name}.${_build} AND TEST tests/${_name}.mpirun=2.${_build})
      set_tests_properties(tests/${_name}.${_build} tests/${_name}.mpirun=2.${_build}
        PROPERTIES RESOURCE_LOCK executable_${_name})
    endif()
  endforeach()
endforeach()

# Bad input: the executable must stop with exit code 1 and a message naming
# the parameter (see bad_input/README).
file(GLOB _bad_inputs ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/*.prm)
foreach(_prm ${_bad_inputs})
  get_filename_component(_name ${_prm} NAME_WE)
  add_test(NAME bad_input/${_name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/check.sh
            $<TARGET_FILE:perideal> ${_prm}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
add_test(NAME bad_input/missing_file
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/check.sh
          $<TARGET_FILE:perideal> ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/no_such_file.prm
          "cannot open the parameter file"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# A file of zero bytes (it cannot carry the "# expect:" line).
add_test(NAME bad_input/empty_file
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/check.sh
          $<TARGET_FILE:perideal> ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/empty/empty.prm
          "is empty"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# A binary file (the program itself): one line naming the file, not its
# bytes.
add_test(NAME bad_input/binary_file
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/check.sh
          $<TARGET_FILE:perideal> $<TARGET_FILE:perideal>
          "is not a text file: line 1 holds the control byte 0x02"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# DOS and old Mac line ends read as the shipped scenes do.
add_test(NAME bad_input/crlf
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/crlf.sh
          $<TARGET_FILE:perideal> ${CMAKE_SOURCE_DIR}/prm
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Bad input on two processes: every process ends with exit code 1, one
# message, no hang.
add_test(NAME bad_input/parallel
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/parallel.sh
          $<TARGET_FILE:perideal> ${CMAKE_CURRENT_SOURCE_DIR}/bad_input
          ${DEAL_II_MPIEXEC}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Fuzz test: mutants of the shipped scenes end with exit code 0, 1 or 2
# within a time bound, and an exit code 1 with one line naming a parameter
# or a line (fuzz/README); the checker itself must catch a crash.
# The mutants run in processes forked from fork_runner, which has loaded
# perideal's libraries once (fuzz/README).
add_executable(fuzz_fork_runner ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fork_runner.cc)
deal_ii_setup_target(fuzz_fork_runner)
target_link_libraries(fuzz_fork_runner perideal_lib)
add_test(NAME fuzz/prm_mutations
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/prm_mutations.py
          $<TARGET_FILE:fuzz_fork_runner> $<TARGET_FILE:perideal> ${CMAKE_SOURCE_DIR}/prm
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(fuzz/prm_mutations PROPERTIES TIMEOUT 300)
add_test(NAME fuzz/checker_catches_failures
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/check_checker.sh
          ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/prm_mutations.py
          $<TARGET_FILE:fuzz_fork_runner> $<TARGET_FILE:perideal> ${CMAKE_SOURCE_DIR}/prm
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Command line: help, unknown option, printed parameters, instability,
# field series, and the field pieces of a run on two processes.
foreach(_case help unknown_option print_parameters unstable fields parallel_fields
        study study_parallel earlier_results checkpoints_file restart_twice
        variant_in_include restart_elsewhere long_line
        thread_variable json_input byte_order_mark probe_roundoff memory_estimate
        structured_input_errors mesh_files empty_rank_fields study_refused_run
        study_stop_resume output_write_fails output_fails_whole
        prescribed_initial_velocity study_arrays include_relative)
  add_test(NAME cli/${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check.sh
            $<TARGET_FILE:perideal> ${_case} ${CMAKE_CURRENT_SOURCE_DIR}/cli
            ${DEAL_II_MPIEXEC}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# Stability at the extremes: the energy check and the set-up warnings.
foreach(_case large_step large_step_parallel damping_cause fracture_margin
        above_critical
        above_critical_sparse_output below_critical
        warning_horizon warning_poisson warning_poisson_fem warning_shape_tensor warning_zone_slaved fixed_step_stop small_amplitude
        fracture_step_notched_bar_2.015 fracture_step_notched_bar_3.015
        fracture_step_notched_bar_4.015 fracture_step_notched_bar_low_rate_2.015
        fracture_step_notched_bar_low_rate_3.015 fracture_step_notched_bar_low_rate_4.015)
  add_test(NAME stability/${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability/check.sh
            $<TARGET_FILE:perideal> ${_case} ${CMAKE_SOURCE_DIR}/prm
            ${DEAL_II_MPIEXEC}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# Checkpoints and restarts: resumed runs identical to uninterrupted ones,
# on 1 and 2 processes, after SIGTERM, from damaged checkpoints.
foreach(_case notched_bar coupled_notched_bar notched_bar_parallel
        coupled_notched_bar_parallel sigterm sigterm_setup damaged_checkpoint
        changed_horizon mesh_changed fields_deleted)
  add_test(NAME restart/${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart/check.sh
            $<TARGET_FILE:perideal> ${_case} ${CMAKE_SOURCE_DIR}/prm
            ${DEAL_II_MPIEXEC}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# Application tests: a .prm run through perideal, a chosen output table
# compared by numdiff with one computed from formulas by NAME_reference.py.
# Tolerances per column (fields: 12-17 stresses [Pa], 24 von Mises [Pa],
# everything else relative).
add_test(NAME app/stretch_rotate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/check.sh
          $<TARGET_FILE:perideal> stretch_rotate probes.csv
          -r 1e-9 -a 1e-2:12-17 -a 1e-2:24 -a 1e-15:6-11 -a 1e-15:18-23
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Formatting: every source file is clang-formatted (deal.II style).
find_program(CLANG_FORMAT_EXECUTABLE NAMES clang-format-14 clang-format)
if(CLANG_FORMAT_EXECUTABLE)
  add_test(NAME style/clang_format
    COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-format.sh
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()

# Application tests on a run's own output files (tables and HDF5 fields),
# checked by NAME_check.py against properties stated there.
add_test(NAME app/notched_bar_low_rate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/check_output.sh
          $<TARGET_FILE:perideal>
          ${CMAKE_CURRENT_SOURCE_DIR}/../prm/notched_bar_low_rate.prm
          ${CMAKE_CURRENT_SOURCE_DIR}/app/notched_bar_low_rate_check.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Regression of the shipped scenes: probes.csv and statistics.csv of every
# prm/ file against the tables of the code before the restructure.
include(${CMAKE_CURRENT_SOURCE_DIR}/regression/regression.cmake)

# The module graph: include lines checked against the table, and the build
# trees that make a forbidden include fail to compile.
add_test(NAME modules/include_lines
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/modules/check_includes.sh ${CMAKE_SOURCE_DIR})
set(_include_flags)
foreach(_dir ${DEAL_II_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
  list(APPEND _include_flags -I${_dir})
endforeach()
add_test(NAME modules/forbidden_include_fails_to_build
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/modules/forbidden_include.sh
          ${CMAKE_CXX_COMPILER} ${CMAKE_BINARY_DIR}/module_includes ${_include_flags})
