# softfinger::models: contact mechanics (pressure profiles, contact size, limit surfaces).
# No Bullet here: dependencies point sim -> plugin -> models.
add_library(softfinger_models
  src/fingertip_shape.cpp
  src/pressure_profile.cpp
  src/contact_size.cpp
  src/hertz_contact.cpp
  src/hertz_shape_table.cpp
  src/tanh_sinh.cpp
  src/limit_surface.cpp
  src/fingertip.cpp
  src/pitch_table.cpp
  src/soft_finger_law.cpp
  src/line_contact.cpp
  src/integrated_limit_surface.cpp
  src/elliptical_patch.cpp
  src/ellipse_pitch_table.cpp)
add_library(softfinger::models ALIAS softfinger_models)
set_target_properties(softfinger_models PROPERTIES EXPORT_NAME models OUTPUT_NAME softfinger_models)
target_include_directories(softfinger_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Threads: the integrated limit surface builds its beta slices in parallel.
find_package(Threads REQUIRED)
target_link_libraries(softfinger_models PUBLIC Eigen3::Eigen Threads::Threads PRIVATE softfinger_warnings)

install(TARGETS softfinger_models EXPORT softfingerTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
