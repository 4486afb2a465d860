# A downstream project, used by the install test: find_package(softfinger) from an installed
# prefix and link the exported targets, softfinger::sim included (which brings the other two).
cmake_minimum_required(VERSION 3.25)
project(softfinger_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(softfinger REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE softfinger::sim)
# The package's URDF folder, for run_scenario's urdf_dir.
target_compile_definitions(consumer PRIVATE CONSUMER_URDF_DIR="${softfinger_URDF_DIR}")
