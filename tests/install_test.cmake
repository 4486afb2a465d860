# Run by ctest (install.find_package_consumer): cmake --install into a scratch prefix, then
#  1. the installed command, moved to another folder (the install is relocatable), runs
#     `simulate` and `compare` from elsewhere and finds its URDFs beside itself, not in the source
#     tree or the configure-time prefix (the scenario JSON names the files it ran);
#  2. a consumer project does find_package(softfinger) and links softfinger::sim, with every
#     dependency found by the package itself.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/installed
                RESULT_VARIABLE result OUTPUT_QUIET)
if(result)
  message(FATAL_ERROR "cmake --install failed: ${result}")
endif()
file(RENAME ${WORK_DIR}/installed ${WORK_DIR}/prefix)
set(prefix ${WORK_DIR}/prefix)
file(MAKE_DIRECTORY ${WORK_DIR}/elsewhere)

# Runs the installed command from elsewhere, without $SOFTFINGER_URDF_DIR; its stdout in `out`.
function(run_installed out)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=SOFTFINGER_URDF_DIR ${prefix}/bin/softfinger ${ARGN}
                  WORKING_DIRECTORY ${WORK_DIR}/elsewhere
                  RESULT_VARIABLE result OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(result)
    message(FATAL_ERROR "the installed softfinger ${ARGN} failed (${result}):\n${stderr}")
  endif()
  set(${out} "${stdout}" PARENT_SCOPE)
endfunction()

run_installed(out simulate --scenario hold --fingertip hemisphere --format json)
string(JSON gripper GET "${out}" gripper_urdf)
if(NOT gripper STREQUAL "${prefix}/share/softfinger/urdf/gripper_hemisphere.urdf")
  message(FATAL_ERROR "the moved install ran ${gripper}, not its own URDF")
endif()
run_installed(out compare --format json)
string(JSON simulations GET "${out}" simulations)
message(STATUS "installed compare ran ${simulations} simulations")

execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(result)
  message(FATAL_ERROR "configuring the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(result)
  message(FATAL_ERROR "building the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE result OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(result)
  message(FATAL_ERROR "the consumer failed (${result}):\n${out}\n${err}")
endif()
string(FIND "${out}" "${prefix}/share/softfinger/urdf/gripper_hemisphere.urdf" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the consumer did not run the package's URDFs (softfinger_URDF_DIR):\n${out}")
endif()
message(STATUS "consumer printed ${out}")
