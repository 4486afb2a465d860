# urdfdom (the URDF model) and TinyXML2 (the softfinger extension elements in the same file) as
# the INTERFACE target softfinger_urdf_deps, included by sim/CMakeLists.txt. Both come from
# pkg-config (Debian: liburdfdom-dev, libtinyxml2-dev). urdfdom itself uses TinyXML 1 on Debian 12
# and brings console_bridge, whose output handler the loader uses to capture urdfdom's messages.
#
# Only sim/urdf/src includes these headers (the public loader header does not), so consumers of the
# installed package need the libraries but not the include paths: the installed interface names
# the system libraries directly instead of the build tree's imported pkg-config targets.
find_package(PkgConfig REQUIRED)
if(NOT TARGET PkgConfig::SOFTFINGER_URDFDOM)
  pkg_check_modules(SOFTFINGER_URDFDOM REQUIRED IMPORTED_TARGET GLOBAL urdfdom console_bridge)
endif()
if(NOT TARGET PkgConfig::SOFTFINGER_TINYXML2)
  pkg_check_modules(SOFTFINGER_TINYXML2 REQUIRED IMPORTED_TARGET GLOBAL tinyxml2)
endif()

if(NOT TARGET softfinger_urdf_deps)
  add_library(softfinger_urdf_deps INTERFACE)
  target_link_libraries(softfinger_urdf_deps INTERFACE
    $<BUILD_INTERFACE:PkgConfig::SOFTFINGER_URDFDOM>
    $<BUILD_INTERFACE:PkgConfig::SOFTFINGER_TINYXML2>
    $<INSTALL_INTERFACE:urdfdom_model$<SEMICOLON>console_bridge$<SEMICOLON>tinyxml2>)
  install(TARGETS softfinger_urdf_deps EXPORT softfingerTargets)
endif()
