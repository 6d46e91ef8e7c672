# Installs the build tree into a scratch prefix, builds tests/install/consumer against it
# with find_package(kinsweep), and runs its programs. The `install_consumer` test.
#   cmake -DBUILD_DIR=<tree> -DSOURCE_DIR=<source> -DWORK_DIR=<scratch> -P run.cmake
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
macro(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endmacro()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK_DIR}/build -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer_core)
set(model ${prefix}/share/kinsweep/models/justin_like/justin_like.yaml)
run(${WORK_DIR}/build/consumer_load ${model})
if(EXISTS ${WORK_DIR}/build/consumer_ompl)
  run(${WORK_DIR}/build/consumer_ompl ${model})
endif()
