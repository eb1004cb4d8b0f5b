# Installs the build into a fresh prefix, then configures, builds and runs the outside
# project in install_consumer/ against it, with the build's compiler and flags.
# cmake -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= -DGENERATOR= -DC_COMPILER= -DCXX_COMPILER=
#       -DBUILD_TYPE= -DCXX_FLAGS= -DCXX_FLAGS_CONFIG= -P install_consumer.cmake
string(TIMESTAMP start %s)
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  set(output "${out}" PARENT_SCOPE)
  string(TIMESTAMP now %s)
  math(EXPR seconds "${now} - ${start}")
  message(STATUS "${what}: done (${seconds} s since the start)")
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
# Relocatable: nothing installed may point back into the source or the build tree.
file(GLOB_RECURSE exported ${prefix}/lib/cmake/gripper_eval/*.cmake)
foreach(file ${exported})
  file(READ ${file} text)
  foreach(tree ${SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${text}" "${tree}/" at)
    if(at GREATER -1)
      message(FATAL_ERROR "${file} names ${tree}")
    endif()
  endforeach()
endforeach()

string(TOUPPER "${BUILD_TYPE}" config)
run("configure" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install_consumer -B ${WORK_DIR}/build
    -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_CXX_FLAGS_${config}=${CXX_FLAGS_CONFIG}")
run("build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("run" ${WORK_DIR}/build/consumer ${SOURCE_DIR})
message(STATUS "${output}")
if(NOT output MATCHES "table_cylinders, c_flat: S = 0\\.[0-9]+, [1-9][0-9]* episodes")
  message(FATAL_ERROR "unexpected output of the consumer:\n${output}")
endif()
string(TIMESTAMP end %s)
math(EXPR seconds "${end} - ${start}")
message(STATUS "install_consumer: installed, built and ran in ${seconds} s")
