find_package(GTest CONFIG QUIET)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "GoogleTest not found: install the Debian package 'libgtest-dev' (or run ./setup.sh)")
endif()
find_package(benchmark CONFIG QUIET)
if(NOT benchmark_FOUND)
  message(FATAL_ERROR "Google Benchmark not found: install the Debian package 'libbenchmark-dev' (or run ./setup.sh)")
endif()
include(GoogleTest)

# unit and physics tests: tests/<stage>/*_test.cpp mirror src/<stage>/*.cpp, one executable
# per stage so that a stage's tests build on their own
set(PANCAKE_TEST_DEFS
  PANCAKE_BINARY="$<TARGET_FILE:pancake>"
  PANCAKE_TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
  PANCAKE_SCENES="${CMAKE_SOURCE_DIR}/scenes")
foreach(stage core scene io render plot app study)
  file(GLOB_RECURSE _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*_test.cpp)
  if(_sources)
    add_executable(pancake_${stage}_tests ${_sources} test_support.cpp)
    target_include_directories(pancake_${stage}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(pancake_${stage}_tests PRIVATE pancake_lib GTest::gtest GTest::gtest_main)
    target_compile_definitions(pancake_${stage}_tests PRIVATE ${PANCAKE_TEST_DEFS})
    add_dependencies(pancake_${stage}_tests pancake)
    gtest_discover_tests(pancake_${stage}_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS ${stage})
  endif()
endforeach()

# hard cases that must stay stable: a label of their own (ctest -L stability)
file(GLOB PANCAKE_STABILITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stability/*_test.cpp)
if(PANCAKE_STABILITY_SOURCES)
  add_executable(pancake_stability_tests ${PANCAKE_STABILITY_SOURCES} test_support.cpp)
  target_include_directories(pancake_stability_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(pancake_stability_tests PRIVATE pancake_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(pancake_stability_tests PRIVATE ${PANCAKE_TEST_DEFS})
  add_dependencies(pancake_stability_tests pancake)
  gtest_discover_tests(pancake_stability_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS stability)
endif()

# the paper study's analysis scripts (scenes/paper/pile_law.py, sweep_table.py), where Python is
# installed (it is not one of pancake's dependencies: the scripts read runs, they do not make them)
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME PileLaw.GivesBackTheThrustLawOfASyntheticRun
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/paper/pile_law_test.py
                   ${CMAKE_SOURCE_DIR}/scenes/paper/pile_law.py)
  set_tests_properties(PileLaw.GivesBackTheThrustLawOfASyntheticRun PROPERTIES LABELS paper)
  add_test(NAME SweepTable.TablesOfTwoSyntheticRuns
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/paper/sweep_table_test.py
                   ${CMAKE_SOURCE_DIR}/scenes/paper/sweep_table.py)
  set_tests_properties(SweepTable.TablesOfTwoSyntheticRuns PROPERTIES LABELS paper)
else()
  message(STATUS "python3 not found: the tests of scenes/paper/pile_law.py and sweep_table.py are left out")
endif()

# the script that carries the full-length Figure 3 sweep between machines
# (scenes/paper/fig3_carry.sh): saved, restored and resumed, the same bytes
add_test(NAME Fig3Carry.SavedRestoredAndResumedSweepEndsWithTheSameBytes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper/fig3_carry_test.sh $<TARGET_FILE:pancake>
                 ${CMAKE_SOURCE_DIR}/scenes/paper/fig3_carry.sh ${CMAKE_SOURCE_DIR}/scenes/paper/short-H3.5.toml)
set_tests_properties(Fig3Carry.SavedRestoredAndResumedSweepEndsWithTheSameBytes PROPERTIES LABELS paper)

# micro-benchmarks: built with the rest, run by hand (never as tests)
file(GLOB PANCAKE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
if(PANCAKE_BENCH_SOURCES)
  add_executable(pancake_bench ${PANCAKE_BENCH_SOURCES})
  target_link_libraries(pancake_bench PRIVATE pancake_lib benchmark::benchmark benchmark::benchmark_main)
endif()
