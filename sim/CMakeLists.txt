# sim/ in three layers over models and plugin, each its own folder and library (sources by glob in
# <layer>/src, public headers in <layer>/include/softfinger/sim), and the command on top:
#
#   urdf/       softfinger::urdf       the URDF loader (urdfdom and the softfinger:* extension
#                                      elements), the gripper handle, where the URDFs are found
#   reports/    softfinger::reports    text and JSON output, files written whole, figures, the
#                                      paper's tables and the model reports
#   scenarios/  softfinger::scenarios  the pinch scene, the gripper scenarios and compare (on urdf
#                                      and reports)
#   app/        the `softfinger` command, one file per subcommand
#
# softfinger::sim is the three together: what a downstream project links.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# urdfdom + tinyxml2 as the INTERFACE target softfinger_urdf_deps.
include(${CMAKE_CURRENT_SOURCE_DIR}/urdf/urdf_deps.cmake)

# What the layers' sources (and the command's, with CLI11) have in common, precompiled if
# SOFTFINGER_PRECOMPILE_HEADERS.
set(SOFTFINGER_SIM_PCH_HEADERS <nlohmann/json.hpp> <btBulletDynamicsCommon.h> <Eigen/Core>
    <algorithm> <cmath> <filesystem> <fstream> <functional> <map> <memory> <optional> <sstream>
    <stdexcept> <string> <string_view> <variant> <vector>)

function(softfinger_sim_layer layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/src/*.cpp)
  add_library(softfinger_${layer} ${sources})
  add_library(softfinger::${layer} ALIAS softfinger_${layer})
  set_target_properties(softfinger_${layer} PROPERTIES EXPORT_NAME ${layer} OUTPUT_NAME softfinger_${layer})
  target_include_directories(softfinger_${layer} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${layer}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(softfinger_${layer} PRIVATE softfinger_warnings)
  softfinger_precompile_headers(softfinger_${layer} ${SOFTFINGER_SIM_PCH_HEADERS})
  install(TARGETS softfinger_${layer} EXPORT softfingerTargets)
  install(DIRECTORY ${layer}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

softfinger_sim_layer(urdf)
target_link_libraries(softfinger_urdf PUBLIC softfinger::plugin softfinger_urdf_deps)
# Where urdf_directory() (resources.hpp) finds urdf/: the source tree, or the installed copy.
target_compile_definitions(softfinger_urdf PRIVATE
  SOFTFINGER_SOURCE_URDF_DIR="${PROJECT_SOURCE_DIR}/urdf"
  SOFTFINGER_INSTALLED_URDF_DIR="${CMAKE_INSTALL_FULL_DATADIR}/softfinger/urdf")

softfinger_sim_layer(reports)
target_link_libraries(softfinger_reports PUBLIC softfinger::plugin nlohmann_json::nlohmann_json)

softfinger_sim_layer(scenarios)
target_link_libraries(softfinger_scenarios PUBLIC softfinger::urdf softfinger::reports)
# The sweep spec may be YAML (sweep.hpp).
find_package(yaml-cpp REQUIRED)
target_link_libraries(softfinger_scenarios PRIVATE yaml-cpp)

add_library(softfinger_sim INTERFACE)
add_library(softfinger::sim ALIAS softfinger_sim)
set_target_properties(softfinger_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(softfinger_sim INTERFACE softfinger::scenarios)
install(TARGETS softfinger_sim EXPORT softfingerTargets)

# The command: main.cpp, and the subcommands (the other files of app/) as an object library, which
# a fuzzing build's cli_fuzz links too (tests/fuzz) rather than compiling them again. Objects, not a
# static library: each subcommand registers itself from a static object that nothing else refers
# to, which the linker would leave out of an archive.
file(GLOB SOFTFINGER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
set(SOFTFINGER_APP_MAIN ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
list(REMOVE_ITEM SOFTFINGER_APP_SOURCES ${SOFTFINGER_APP_MAIN})
add_library(softfinger_commands OBJECT ${SOFTFINGER_APP_SOURCES})
target_link_libraries(softfinger_commands PUBLIC softfinger::sim CLI11::CLI11 PRIVATE softfinger_warnings)
softfinger_precompile_headers(softfinger_commands <CLI/CLI.hpp> ${SOFTFINGER_SIM_PCH_HEADERS} <iostream>)
add_executable(softfinger ${SOFTFINGER_APP_MAIN})
target_link_libraries(softfinger PRIVATE softfinger_commands softfinger_warnings)
install(TARGETS softfinger RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/urdf/ DESTINATION ${CMAKE_INSTALL_DATADIR}/softfinger/urdf)
