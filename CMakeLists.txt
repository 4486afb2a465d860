cmake_minimum_required(VERSION 3.25)
project(softfinger VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Soft-finger contact model (elliptical limit surface) for Bullet")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SOFTFINGER_DOUBLE "Build against Bullet's double-precision libraries (bullet-float64)" OFF)
option(SOFTFINGER_BUILD_TESTS "Build the GoogleTest suite and the benchmarks" ON)
option(SOFTFINGER_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
# Precompiled headers: the third-party and standard headers that every source file of a target
# parses again (JSON, CLI11, Bullet, Eigen, GoogleTest), a third to a half of a file's compile time
# under the sanitizers (measured). Off by default, so that the default build checks that every
# file includes what it uses; .ci/sanitize's build turns it on.
option(SOFTFINGER_PRECOMPILE_HEADERS "Precompile the third-party headers each target shares" OFF)
# softfinger_precompile_headers(<target> <header>...): those headers precompiled for the target's
# own sources, if SOFTFINGER_PRECOMPILE_HEADERS (one precompiled header per target: clang refuses
# one built with other flags, such as -fPIC against -fPIE or other sanitizers).
function(softfinger_precompile_headers target)
  if(SOFTFINGER_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Warnings on and clean for everything we compile (-Wall -Wextra).
add_library(softfinger_warnings INTERFACE)
target_compile_options(softfinger_warnings INTERFACE -Wall -Wextra -Wpedantic)
install(TARGETS softfinger_warnings EXPORT softfingerTargets)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(models)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plugin/CMakeLists.txt)
  add_subdirectory(plugin)
endif()
add_subdirectory(sim)

if(SOFTFINGER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOFTFINGER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installable package: find_package(softfinger) gives softfinger::models (and ::plugin, ::sim).
install(EXPORT softfingerTargets NAMESPACE softfinger:: FILE softfingerTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softfinger)
# The package config is small enough to live here rather than in a cmake/ folder.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/softfingerConfig.cmake.in [=[
@PACKAGE_INIT@
# The installed gripper and object URDFs, relative to this file (the install may have moved). Set
# before find_dependency: other packages' configs redefine PACKAGE_PREFIX_DIR.
set_and_check(softfinger_URDF_DIR "@PACKAGE_SOFTFINGER_URDF_INSTALL_DIR@")
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 NO_MODULE)
find_dependency(Threads)
# softfinger::sim's public interface: nlohmann_json (its JSON reports); urdfdom, console_bridge
# and tinyxml2 are linked by name (softfinger_urdf_deps).
find_dependency(nlohmann_json 3.10)
# softfinger::scenarios reads YAML sweep specs (a static library's private dependency).
find_dependency(yaml-cpp)
set(SOFTFINGER_DOUBLE @SOFTFINGER_DOUBLE@)
if(EXISTS "${CMAKE_CURRENT_LIST_DIR}/softfingerPluginDeps.cmake")
  include("${CMAKE_CURRENT_LIST_DIR}/softfingerPluginDeps.cmake")
endif()
include("${CMAKE_CURRENT_LIST_DIR}/softfingerTargets.cmake")
check_required_components(softfinger)
]=])
set(SOFTFINGER_URDF_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/softfinger/urdf)
configure_package_config_file(${CMAKE_CURRENT_BINARY_DIR}/softfingerConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/softfingerConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softfinger
  PATH_VARS SOFTFINGER_URDF_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/softfingerConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/softfingerConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/softfingerConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softfinger)

# The project's own documentation of the physics (docs/model.md, bullet.md, joint-coupling.md).
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
