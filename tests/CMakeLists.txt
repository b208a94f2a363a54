# One test executable per module folder (tests/<module>/*.cpp), compiled
# against that module's include view plus io's (tests may round-trip through
# files), and linked to the module and io only.
include(GoogleTest)
file(GLOB POLYDEM_TEST_MODULES LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(module ${POLYDEM_TEST_MODULES})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${module} AND module IN_LIST POLYDEM_MODULES)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
    if(sources)
      set(target test_${module})
      add_executable(${target} ${sources})
      polydem_closure(${module} seen)
      polydem_closure(io seen_io)
      list(APPEND seen ${seen_io})
      list(REMOVE_DUPLICATES seen)
      polydem_include_view(test_${module} view ${seen})
      target_include_directories(${target} PRIVATE ${view})
      target_link_libraries(${target} PRIVATE polydem_${module} polydem_io GTest::gtest_main
                                              nlohmann_json::nlohmann_json TBB::tbb)
      # The CGAL oracles in tests are deliberately independent of src/.
      if(module STREQUAL "contact" OR module STREQUAL "geometry")
        target_link_libraries(${target} PRIVATE CGAL::CGAL)
      endif()
      target_compile_definitions(${target} PRIVATE POLYDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   POLYDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
      gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
    endif()
  endif()
endforeach()

# The house rules: every #include follows the module arrows.
add_test(NAME check_includes
         COMMAND ${CMAKE_COMMAND} -DPOLYDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)
set_tests_properties(check_includes PROPERTIES LABELS house)
# ... and it can fail: a fixture tree with five known include violations and
# eight lines of a library that start a program (src/scenes/runs_a_program.cpp);
# the comments, threads and look-alike names after them, and a tool that
# starts one, are not reported.
add_test(NAME check_includes_catches_violations
         COMMAND ${CMAKE_COMMAND} -DPOLYDEM_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/house/violations
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)
set_tests_properties(check_includes_catches_violations PROPERTIES LABELS house
  PASS_REGULAR_EXPRESSION "src/contact/uses_dynamics.cpp:2: .*runs_a_program.cpp:5: .*runs_a_program.cpp:6: .*runs_a_program.cpp:10: .*runs_a_program.cpp:11: .*runs_a_program.cpp:12: .*runs_a_program.cpp:13: .*runs_a_program.cpp:14: .*runs_a_program.cpp:15: .*tools/tool.cpp:2: .*check_includes: 5 include\\(s\\) break the module arrows, 8 line\\(s\\)"
  FAIL_REGULAR_EXPRESSION "runs_a_program.cpp:(1[6-9]|[1-4]|[7-9]):|tools/tool.cpp:[3-9]:")

# The scale-out route of docs/scale-out.md (GNU parallel jobs, then merge).
add_test(NAME scale_out_gnu_parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/scale_out_parallel.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(scale_out_gnu_parallel PROPERTIES LABELS "tools;slow" TIMEOUT 900)

# Long runs lose nothing: SIGKILL at several moments, resume, same bytes.
add_test(NAME kill_and_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/kill_resume.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(kill_and_resume PROPERTIES LABELS "tools;slow" TIMEOUT 900)

# A failed rewrite (file size limit, full tmpfs) leaves an earlier run's results.
add_test(NAME full_disk_keeps_results
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/full_disk.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(full_disk_keeps_results PROPERTIES LABELS tools TIMEOUT 300)

# polyshear study: settings, shared reference, angles from each run, reuse.
add_test(NAME trade_study_runs_and_reuses
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/trade_study.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(trade_study_runs_and_reuses PROPERTIES LABELS tools TIMEOUT 600)

# The paper's finding (spheres shear weaker than polyhedra) is a measurement,
# not a test: scripts/paper-finding runs it (docs/tradeoff.md, Representation).
