# Installs the irk build in IRK_BUILD_DIR into WORK_DIR/prefix, then builds and runs the consumer
# project in CONSUMER_SOURCE_DIR against it. Fails on any error.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${IRK_BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer ${ROBOT} RESULT_VARIABLE rc
                OUTPUT_VARIABLE out)
message(STATUS "consumer said: ${out}")
if(rc OR NOT out MATCHES "joints=4" OR NOT out MATCHES "capsules=4")
  message(FATAL_ERROR "the consumer failed (${rc}): ${out}")
endif()

# The C++ example builds against the installed irk on its own.
if(EXAMPLE_SOURCE_DIR)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${EXAMPLE_SOURCE_DIR} -B ${WORK_DIR}/example
                          -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc)
    execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/example RESULT_VARIABLE rc OUTPUT_QUIET)
  endif()
  if(rc)
    message(FATAL_ERROR "building examples/cpp against the installed irk failed: ${rc}")
  endif()
endif()

# The Python package imports from the prefix's site-packages (and from nowhere else).
if(PYTHON)
  set(site ${WORK_DIR}/prefix/${PYTHON_SITE})
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} PYTHONDONTWRITEBYTECODE=1 ${PYTHON} -c
                  "import irk, pathlib; assert pathlib.Path(irk.__file__).resolve().is_relative_to(pathlib.Path('${site}').resolve()), irk.__file__; m = irk.RobotModel.from_urdf('${ROBOT}', tip='tip'); assert (pathlib.Path(irk.__file__).parent / '_irk.pyi').is_file(); print(f'python joints={m.num_joints}')"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY ${WORK_DIR})
  if(rc OR NOT out MATCHES "python joints=4")
    message(FATAL_ERROR "importing the installed Python package failed (${rc}): ${out} ${err}")
  endif()
  message(STATUS "the installed package said: ${out}")
endif()
