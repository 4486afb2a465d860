# libFuzzer targets, one per parser of user input (configure with -DSOFTFINGER_FUZZ=ON and clang;
# .ci/sanitize builds and runs them):
#   urdf_loader_fuzz  a URDF file through UrdfModel::load (urdf_loader_fuzz.cpp)
#   cli_fuzz          the `softfinger` command line (cli_fuzz.cpp)
#   sweep_spec_fuzz   a sweep spec through read_sweep_spec (sweep_spec_fuzz.cpp)
# Seeds are in corpus/<target>/, dictionaries in <target>.dict. Run one by hand on a scratch copy
# of its seeds, so that the corpus in the repository stays as it is:
#   cp -r tests/fuzz/corpus/cli_fuzz /tmp/cli && build-sanitize/tests/fuzz/cli_fuzz /tmp/cli \
#     -dict=tests/fuzz/cli_fuzz.dict -max_total_time=60
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SOFTFINGER_FUZZ=ON needs clang (libFuzzer is part of clang), but the C++ "
                      "compiler is ${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a "
                      "separate build with -DCMAKE_CXX_COMPILER=clang++ -DSOFTFINGER_FUZZ=ON.")
endif()

# The sanitizers' checks on every line of the project's code, and libFuzzer's coverage
# instrumentation (-fsanitize=fuzzer-no-link: SanitizerCoverage's edge counters and comparison
# traces) on the code that turns the fuzzed inputs into actions. Two ways:
# - SOFTFINGER_FUZZ_INSTRUMENTED_BUILD=ON: the whole build is already compiled with
#   -fsanitize=address,undefined (in CMAKE_CXX_FLAGS; .ci/sanitize's one build for the sanitized
#   suite and the fuzzers), and the coverage is added here to the libraries the targets explore, so
#   that the targets link the project's libraries as they are. Not to the plugin (Bullet's solver
#   loop, which the URDF target steps only once) nor to the tests: there the counters cost the
#   sanitized suite more than the sanitizers themselves (a simulation twice as slow, measured) and
#   guide no fuzzer.
# - otherwise the sources of the project's libraries are compiled once more into
#   softfinger_fuzz_code with the sanitizers and the coverage, and the libraries themselves stay as
#   they are.
# Bullet, urdfdom and TinyXML are Debian's, uninstrumented.
option(SOFTFINGER_FUZZ_INSTRUMENTED_BUILD
       "The whole build has the sanitizers: add the fuzzer coverage to the parsers' libraries and link them" OFF)
set(softfinger_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
if(SOFTFINGER_FUZZ_INSTRUMENTED_BUILD)
  if(NOT CMAKE_CXX_FLAGS MATCHES "address" OR NOT CMAKE_CXX_FLAGS MATCHES "undefined")
    message(FATAL_ERROR "SOFTFINGER_FUZZ_INSTRUMENTED_BUILD=ON needs CMAKE_CXX_FLAGS with "
                        "-fsanitize=address,undefined (they are: '${CMAKE_CXX_FLAGS}')")
  endif()
  set(softfinger_fuzz_instrumentation -fsanitize=fuzzer-no-link)  # the sanitizers: CMAKE_CXX_FLAGS
  # What the targets explore: the URDF check and loader (urdf_loader_fuzz), the sweep spec reader
  # and the scenario checks it applies (sweep_spec_fuzz, in the scenarios library), the reports and
  # the models behind the commands that cli_fuzz runs (tables, pitch, limit-surface, contact-size).
  # The command's subcommands (softfinger_commands, sim/CMakeLists.txt) are linked into cli_fuzz
  # as they are; its main() is compiled again below, with the same option.
  foreach(library IN ITEMS softfinger_urdf softfinger_scenarios softfinger_reports softfinger_models
                           softfinger_commands)
    target_compile_options(${library} PRIVATE ${softfinger_fuzz_instrumentation})
  endforeach()
else()
  set(softfinger_fuzz_instrumentation ${softfinger_fuzz_sanitizers} -fsanitize=fuzzer-no-link -g -O2)
endif()

# Imported targets are visible only in the directory that found them and below: the ones the
# project's libraries link are found again here.
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)

if(SOFTFINGER_FUZZ_INSTRUMENTED_BUILD)
  get_target_property(command_libraries softfinger_commands LINK_LIBRARIES)
  list(FILTER command_libraries EXCLUDE REGEX "^::@")  # CMake's markers of calls from other directories
  add_library(softfinger_fuzz_code INTERFACE)
  target_link_libraries(softfinger_fuzz_code INTERFACE ${command_libraries})
else()
  # What the `softfinger` command's subcommands are built on, read from the targets so that this
  # file follows them: the project's compiled libraries behind them (their sources, include
  # directories and definitions, recompiled here) and everything else they link (linked as it is).
  # Interface libraries of the project are looked through.
  set(pending)
  get_target_property(pending softfinger_commands LINK_LIBRARIES)
  set(visited)
  set(fuzz_sources)
  set(fuzz_includes)
  set(fuzz_definitions)
  set(fuzz_external_libraries)
  while(pending)
    list(POP_FRONT pending item)
    if(item MATCHES "^::@")  # CMake's marker of a call from another directory
      continue()
    endif()
    if(NOT TARGET ${item})
      list(APPEND fuzz_external_libraries ${item})
      continue()
    endif()
    get_target_property(aliased ${item} ALIASED_TARGET)
    if(aliased)
      set(item ${aliased})
    endif()
    get_target_property(imported ${item} IMPORTED)
    if(imported OR item STREQUAL "softfinger_warnings")
      list(APPEND fuzz_external_libraries ${item})
      continue()
    endif()
    if(item IN_LIST visited)
      continue()
    endif()
    list(APPEND visited ${item})
    get_target_property(type ${item} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      foreach(property IN ITEMS INCLUDE_DIRECTORIES COMPILE_DEFINITIONS)
        get_target_property(values ${item} INTERFACE_${property})
        if(values)
          list(APPEND fuzz_${property} ${values})
        endif()
      endforeach()
      get_target_property(links ${item} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(sources ${item} SOURCES)
      get_target_property(source_dir ${item} SOURCE_DIR)
      foreach(source IN LISTS sources)
        cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY ${source_dir})
        list(APPEND fuzz_sources ${source})
      endforeach()
      foreach(property IN ITEMS INCLUDE_DIRECTORIES COMPILE_DEFINITIONS)
        get_target_property(values ${item} ${property})
        if(values)
          list(APPEND fuzz_${property} ${values})
        endif()
      endforeach()
      get_target_property(links ${item} LINK_LIBRARIES)
    endif()
    if(links)
      list(APPEND pending ${links})
    endif()
  endwhile()
  list(REMOVE_DUPLICATES fuzz_external_libraries)

  add_library(softfinger_fuzz_code STATIC ${fuzz_sources})
  target_include_directories(softfinger_fuzz_code PUBLIC ${fuzz_INCLUDE_DIRECTORIES})
  target_compile_definitions(softfinger_fuzz_code PUBLIC ${fuzz_COMPILE_DEFINITIONS})
  target_link_libraries(softfinger_fuzz_code PUBLIC ${fuzz_external_libraries})
  target_compile_options(softfinger_fuzz_code PRIVATE ${softfinger_fuzz_instrumentation})
endif()

# softfinger_add_fuzzer(<name> <sources>...): a libFuzzer executable (libFuzzer has its main()).
function(softfinger_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE softfinger_fuzz_code softfinger_warnings)
  target_compile_options(${name} PRIVATE ${softfinger_fuzz_instrumentation})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${softfinger_fuzz_sanitizers})
endfunction()

softfinger_add_fuzzer(urdf_loader_fuzz urdf_loader_fuzz.cpp)
# TinyXML 1 (urdfdom's XML parser) and TinyXML2 (the loader's checks'), to compare their readings of
# each accepted file in a canonical form of the target's own: both come with the loader's
# dependencies (sim/urdf/urdf_deps.cmake).
target_link_libraries(urdf_loader_fuzz PRIVATE PkgConfig::SOFTFINGER_TINYXML PkgConfig::SOFTFINGER_TINYXML2)

# The command's own sources and settings: main.cpp (the `softfinger` target's one source), whose
# main() becomes softfinger_command_main, which cli_fuzz.cpp calls, and the subcommands (the
# softfinger_commands object library's sources).
get_target_property(command_dir softfinger SOURCE_DIR)
get_target_property(command_main softfinger SOURCES)
cmake_path(ABSOLUTE_PATH command_main BASE_DIRECTORY ${command_dir})
get_target_property(command_sources softfinger_commands SOURCES)
set(command_others)
foreach(source IN LISTS command_sources)
  cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY ${command_dir})
  list(APPEND command_others ${source})
endforeach()
cmake_path(GET command_main PARENT_PATH command_main_dir)  # the command's own headers
add_library(softfinger_fuzz_command INTERFACE)
target_include_directories(softfinger_fuzz_command INTERFACE ${command_main_dir})
foreach(target IN ITEMS softfinger softfinger_commands)
  foreach(property IN ITEMS INCLUDE_DIRECTORIES COMPILE_DEFINITIONS)
    get_target_property(values ${target} ${property})
    if(values)
      set_property(TARGET softfinger_fuzz_command APPEND PROPERTY INTERFACE_${property} ${values})
    endif()
  endforeach()
endforeach()

add_library(softfinger_fuzz_command_main OBJECT ${command_main})
target_compile_definitions(softfinger_fuzz_command_main PRIVATE main=softfinger_command_main)
target_compile_options(softfinger_fuzz_command_main PRIVATE ${softfinger_fuzz_instrumentation})
target_link_libraries(softfinger_fuzz_command_main PRIVATE softfinger_fuzz_code softfinger_fuzz_command
                                                           softfinger_warnings)
if(SOFTFINGER_FUZZ_INSTRUMENTED_BUILD)
  set(command_objects $<TARGET_OBJECTS:softfinger_commands>)  # already instrumented (see above)
else()
  set(command_objects ${command_others})  # compiled here with the instrumentation
endif()
softfinger_add_fuzzer(cli_fuzz cli_fuzz.cpp ${command_objects} $<TARGET_OBJECTS:softfinger_fuzz_command_main>)
target_link_libraries(cli_fuzz PRIVATE softfinger_fuzz_command)

softfinger_add_fuzzer(sweep_spec_fuzz sweep_spec_fuzz.cpp)
