# GoogleTest suites and Google Benchmark programs, one folder per library (tests/models,
# tests/plugin, tests/sim), a test file per source file:
#   <name>_test.cpp  -> a GoogleTest executable run by ctest
#   <name>_bench.cpp -> a Google Benchmark executable, built but run by hand (performance is
#                       measured, never asserted on time)
find_package(GTest REQUIRED)
include(GoogleTest)
option(SOFTFINGER_BUILD_BENCHMARKS "Build the Google Benchmark programs (run by hand, never by ctest)" ON)
if(SOFTFINGER_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
# What the test files have in common, precompiled if SOFTFINGER_PRECOMPILE_HEADERS (the top-level
# CMakeLists.txt): one precompiled header per area, below.
set(SOFTFINGER_TEST_PCH_HEADERS
    <gtest/gtest.h> <gmock/gmock.h> <nlohmann/json.hpp> <Eigen/Core> <Eigen/Geometry>
    <algorithm> <array> <cmath> <filesystem> <fstream> <functional> <limits> <map> <memory>
    <numbers> <optional> <sstream> <stdexcept> <string> <variant> <vector>)

# The simulation accuracy tests' independent oracle (tests/oracle/soft_finger_oracle.hpp): the
# model computed again from the inputs' own values with code of its own, so that a bug shared by
# the solver and the library's predictions cannot cancel. It links no softfinger library.
add_library(softfinger_test_oracle STATIC oracle/soft_finger_oracle.cpp oracle/tilted_line_oracle.cpp)
target_include_directories(softfinger_test_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(softfinger_test_oracle PRIVATE PkgConfig::SOFTFINGER_TINYXML2 softfinger_warnings)

# The simulation accuracy tests: simulations checked against that oracle. Their ctest label
# (matched by `ctest -L accuracy`) is what the mutation run (tests/mutation/run_mutations.py) counts as catching a bug.
set(SOFTFINGER_ACCURACY_TESTS
    plugin_soft_finger_solver_test sim_pinch_slip_test sim_pinch_integrated_test sim_pinch_hull_test
    sim_scenario_release_test sim_scenario_pivot_test sim_scenario_hold_test
    sim_scenario_wrist_rotate_test sim_scenario_integrated_test sim_scenario_joint_coupling_test
    sim_scenario_perturbation_test
    sim_compare_test)

# softfinger_add_area_tests(<area> <library target>)
function(softfinger_add_area_tests area library)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  set(pch_owner)
  foreach(source IN LISTS tests)
    get_filename_component(name ${source} NAME_WE)
    add_executable(${area}_${name} ${source})
    target_link_libraries(${area}_${name} PRIVATE ${library} softfinger_test_oracle GTest::gtest
                                                  GTest::gmock GTest::gtest_main softfinger_warnings)
    # One precompiled header per area, built with its first test and used by the others (same
    # flags and definitions); Bullet's headers only where the area's library brings them.
    if(SOFTFINGER_PRECOMPILE_HEADERS)
      if(NOT pch_owner)
        set(pch_owner ${area}_${name})
        set(headers ${SOFTFINGER_TEST_PCH_HEADERS})
        if(NOT area STREQUAL "models")
          list(APPEND headers <btBulletDynamicsCommon.h>)
        endif()
        target_precompile_headers(${pch_owner} PRIVATE ${headers})
      else()
        target_precompile_headers(${area}_${name} REUSE_FROM ${pch_owner})
      endif()
    endif()
    target_include_directories(${area}_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${area}_${name} PRIVATE
      SOFTFINGER_EXE="$<TARGET_FILE:softfinger>"
      SOFTFINGER_URDF_DIR="${PROJECT_SOURCE_DIR}/urdf"
      SOFTFINGER_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
    if(area STREQUAL "sim")  # the CLI contract tests run the real binary
      add_dependencies(${area}_${name} softfinger)
    endif()
    # One label per test (gtest_discover_tests cannot pass a list): "<area>" or
    # "<area>-accuracy", which `ctest -L <area>` and `ctest -L accuracy` both match.
    set(label ${area})
    if(${area}_${name} IN_LIST SOFTFINGER_ACCURACY_TESTS)
      set(label ${area}-accuracy)
    endif()
    # pinch_command_test.cpp's processes all write the command's stderr to one file of that name
    # in TempDir(): ctest never runs two of its tests at once.
    set(lock)
    if(${area}_${name} STREQUAL "sim_pinch_command_test")
      set(lock RESOURCE_LOCK pinch_command_err.txt)
    endif()
    gtest_discover_tests(${area}_${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${label} ${lock})
  endforeach()
  set(benches)
  if(SOFTFINGER_BUILD_BENCHMARKS)
    file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_bench.cpp)
  endif()
  foreach(source IN LISTS benches)
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ${library} benchmark::benchmark benchmark::benchmark_main
                                          softfinger_warnings)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    if(area STREQUAL "sim")  # sweep_slurm_bench runs the real binary, as the CLI tests do
      target_compile_definitions(${name} PRIVATE SOFTFINGER_EXE="$<TARGET_FILE:softfinger>")
      add_dependencies(${name} softfinger)
    endif()
  endforeach()
endfunction()

softfinger_add_area_tests(models softfinger::models)
if(TARGET softfinger_plugin)
  softfinger_add_area_tests(plugin softfinger::plugin)

  # The solvers' tests once more with the plugin built under AddressSanitizer and UBSan: the
  # registrations follow the bodies' lives (a fingertip deleted without unregistering, a body
  # built at its address) and the joint coupling indexes Bullet's row pools. The plugin's
  # sources are compiled into the test with the sanitizers; models and Bullet stay as they are.
  option(SOFTFINGER_SANITIZER_TESTS "Build the plugin solver tests under ASan and UBSan" ON)
  if(SOFTFINGER_SANITIZER_TESTS)
    get_target_property(plugin_sources softfinger_plugin SOURCES)
    get_target_property(plugin_dir softfinger_plugin SOURCE_DIR)
    list(TRANSFORM plugin_sources PREPEND ${plugin_dir}/)
    set(sanitizers -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_executable(plugin_soft_finger_solver_sanitized_test plugin/soft_finger_solver_test.cpp
                   plugin/multibody_soft_finger_solver_test.cpp ${plugin_sources})
    target_include_directories(plugin_soft_finger_solver_sanitized_test PRIVATE ${plugin_dir}/include)
    target_link_libraries(plugin_soft_finger_solver_sanitized_test PRIVATE softfinger::models
                          Eigen3::Eigen PkgConfig::SOFTFINGER_BULLET GTest::gtest GTest::gtest_main
                          softfinger_warnings)
    target_compile_options(plugin_soft_finger_solver_sanitized_test PRIVATE ${sanitizers} -O1 -g)
    target_link_options(plugin_soft_finger_solver_sanitized_test PRIVATE ${sanitizers})
    gtest_discover_tests(plugin_soft_finger_solver_sanitized_test DISCOVERY_TIMEOUT 60
                         TEST_PREFIX "sanitized." PROPERTIES LABELS plugin)
  endif()
endif()
softfinger_add_area_tests(sim softfinger::sim)

# The installed package works for a downstream project: install into a scratch prefix,
# configure, build and run tests/data/consumer against it.
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
# COST: these two long tests, declared last, start first (ctest -j runs tests in decreasing cost)
# rather than being left running alone at the end.
set_tests_properties(install.find_package_consumer PROPERTIES
  LABELS install PASS_REGULAR_EXPRESSION "consumer printed 0\\.589049" COST 1000)

# The scenarios across Bullet's solver settings (iterations, time step, warm starting, order,
# split impulse; tests/sim/settings_matrix.cpp). The whole matrix (480 runs, two minutes) runs by
# hand; ctest runs its hardest corner, 10 iterations at 1/240 s with every variant (40 runs), and
# fails if any run is outside its tolerance.
find_package(CLI11 REQUIRED)
add_executable(settings_matrix sim/settings_matrix.cpp)
target_link_libraries(settings_matrix PRIVATE softfinger::sim CLI11::CLI11 softfinger_warnings)
add_test(NAME SettingsMatrix.TenIterationsAtFourMillisecondSteps
         COMMAND settings_matrix --iterations 10 --rate 240 --jobs 2)
set_tests_properties(SettingsMatrix.TenIterationsAtFourMillisecondSteps PROPERTIES LABELS sim COST 500)

# The mutation run (tests/mutation/run_mutations.py): each mutation of tests/mutation/mutations.json
# applied to a scratch copy of the sources, built and tested; fails if a simulation accuracy test
# does not catch one. By hand only (1.5 to 8.5 minutes per mutation, measured): not part of ctest.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_custom_target(mutation-run
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mutation/run_mutations.py
            --source ${PROJECT_SOURCE_DIR} --scratch ${PROJECT_BINARY_DIR}/mutation
    USES_TERMINAL VERBATIM)
endif()
