# Installs the fracture build at FRACTURE_BUILD_DIR into WORK_DIR/prefix, then configures,
# builds and runs the consumer project at CONSUMER_SOURCE_DIR against that install only.
file(REMOVE_RECURSE "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test: command failed (${rc}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install "${FRACTURE_BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
string(REPLACE "," "\\;" components "${COMPONENTS}")
run(${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    "-DFRACTURE_COMPONENTS=${components}" -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build" --parallel 2)
run("${WORK_DIR}/build/consumer")
