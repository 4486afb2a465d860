# urdfdom (the URDF model), TinyXML2 (the softfinger extension elements in the same file, and the
# checks of the standard ones), TinyXML 1 (urdfdom's own parser: the loader compares its reading of
# the file with the checks', urdfdom_reading.hpp), assimp
# (collision meshes: STL, OBJ, DAE) and Bullet's HACD (convex decomposition of concave meshes) as
# the INTERFACE target softfinger_urdf_deps, included by sim/CMakeLists.txt. The first three come
# from pkg-config (Debian: liburdfdom-dev, libtinyxml2-dev, libtinyxml-dev, libassimp-dev). urdfdom
# uses TinyXML 1 on Debian 12 and brings console_bridge, whose output handler the loader uses to
# capture urdfdom's messages.
#
# HACD (Debian: libbullet-extras-dev) has neither a pkg-config file nor a CMake config (Bullet's
# BulletConfig.cmake does not list it): its header is found as <HACD/hacdHACD.h> under Bullet's
# include folder and its library by name. It computes in double whatever Bullet's precision (its
# Real is double); the -float64 build is taken with SOFTFINGER_DOUBLE only to keep to one Bullet
# build.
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
if(NOT TARGET PkgConfig::SOFTFINGER_TINYXML)
  pkg_check_modules(SOFTFINGER_TINYXML REQUIRED IMPORTED_TARGET GLOBAL tinyxml)
endif()

if(NOT TARGET PkgConfig::SOFTFINGER_ASSIMP)
  pkg_check_modules(SOFTFINGER_ASSIMP REQUIRED IMPORTED_TARGET GLOBAL assimp)
endif()
if(SOFTFINGER_DOUBLE)
  set(SOFTFINGER_HACD_NAME HACD-float64)
else()
  set(SOFTFINGER_HACD_NAME HACD)
endif()
find_library(SOFTFINGER_HACD_LIBRARY NAMES ${SOFTFINGER_HACD_NAME})
find_path(SOFTFINGER_HACD_INCLUDE_DIR HACD/hacdHACD.h PATH_SUFFIXES bullet)
if(NOT SOFTFINGER_HACD_LIBRARY OR NOT SOFTFINGER_HACD_INCLUDE_DIR)
  message(FATAL_ERROR "Bullet's HACD (lib${SOFTFINGER_HACD_NAME}, HACD/hacdHACD.h) not found: "
                      "install libbullet-extras-dev (scripts/install-deps.sh)")
endif()

if(NOT TARGET softfinger_urdf_deps)
  add_library(softfinger_urdf_deps INTERFACE)
  target_link_libraries(softfinger_urdf_deps INTERFACE
    $<BUILD_INTERFACE:PkgConfig::SOFTFINGER_URDFDOM>
    $<BUILD_INTERFACE:PkgConfig::SOFTFINGER_TINYXML2>
    $<BUILD_INTERFACE:PkgConfig::SOFTFINGER_TINYXML>
    $<BUILD_INTERFACE:PkgConfig::SOFTFINGER_ASSIMP>
    $<BUILD_INTERFACE:${SOFTFINGER_HACD_LIBRARY}>
    $<INSTALL_INTERFACE:urdfdom_model$<SEMICOLON>console_bridge$<SEMICOLON>tinyxml2$<SEMICOLON>tinyxml$<SEMICOLON>assimp$<SEMICOLON>${SOFTFINGER_HACD_NAME}>)
  target_include_directories(softfinger_urdf_deps SYSTEM INTERFACE
    $<BUILD_INTERFACE:${SOFTFINGER_HACD_INCLUDE_DIR}>)
  install(TARGETS softfinger_urdf_deps EXPORT softfingerTargets)
endif()
