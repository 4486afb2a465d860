# softfinger::sim (scenes, scenarios, reports, figures) and the `softfinger` command.
# Sources are picked up by glob so that each part of sim/ can grow without editing this file.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# urdfdom + tinyxml2 as the INTERFACE target softfinger_urdf_deps (written with the loader).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/urdf_deps.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/urdf_deps.cmake)
endif()

file(GLOB SOFTFINGER_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(softfinger_sim ${SOFTFINGER_SIM_SOURCES})
add_library(softfinger::sim ALIAS softfinger_sim)
set_target_properties(softfinger_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME softfinger_sim)
target_include_directories(softfinger_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(softfinger_sim PUBLIC softfinger::models nlohmann_json::nlohmann_json
                                     PRIVATE softfinger_warnings)
if(TARGET softfinger_plugin)
  target_link_libraries(softfinger_sim PUBLIC softfinger::plugin)
endif()
if(TARGET softfinger_urdf_deps)
  target_link_libraries(softfinger_sim PUBLIC softfinger_urdf_deps)
endif()

# Where urdf_directory() (resources.hpp) finds urdf/: the source tree, or the installed copy.
target_compile_definitions(softfinger_sim PRIVATE
  SOFTFINGER_SOURCE_URDF_DIR="${PROJECT_SOURCE_DIR}/urdf"
  SOFTFINGER_INSTALLED_URDF_DIR="${CMAKE_INSTALL_FULL_DATADIR}/softfinger/urdf")

file(GLOB SOFTFINGER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(softfinger ${SOFTFINGER_APP_SOURCES})
target_link_libraries(softfinger PRIVATE softfinger::sim CLI11::CLI11 softfinger_warnings)

install(TARGETS softfinger_sim EXPORT softfingerTargets)
install(TARGETS softfinger RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/urdf/ DESTINATION ${CMAKE_INSTALL_DATADIR}/softfinger/urdf)
