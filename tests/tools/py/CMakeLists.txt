# The project's Python environment and its LCM types (label viewer). The fixture viewer.venv makes the
# environment once per build folder (tools/py/venv.py); every Python test of tests/tools runs in it
# through esm_add_python_test, defined here, before the view and video folders use it.
add_test(NAME viewer.venv COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/py/venv.py --build ${CMAKE_BINARY_DIR})
set_tests_properties(viewer.venv PROPERTIES LABELS viewer FIXTURES_SETUP esm_venv TIMEOUT 900)

# esm_add_python_test(NAME SCRIPT [DEBIAN_PYTHON] [PORT N] [REQUIRES FIXTURE...] [SETS_UP FIXTURE] [TIMEOUT S])
# A script of tests/tools run with --build, --port (an LCM port of its own, 0 for none) and --demo (the
# demo log's folder), in the project's environment, or in Debian's python3 (its python3-opencv).
function(esm_add_python_test name script)
  cmake_parse_arguments(ARG "DEBIAN_PYTHON" "PORT;SETS_UP;TIMEOUT" "REQUIRES" ${ARGN})
  set(interpreter ${CMAKE_BINARY_DIR}/venv/bin/python)
  if(ARG_DEBIAN_PYTHON)
    set(interpreter /usr/bin/python3)
  endif()
  if(NOT ARG_PORT)
    set(ARG_PORT 0)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME viewer.${name}
    COMMAND ${interpreter} ${CMAKE_CURRENT_SOURCE_DIR}/${script} --build ${CMAKE_BINARY_DIR} --port ${ARG_PORT}
      --demo ${CMAKE_BINARY_DIR}/tests/tools/demo)
  # PROCESSORS 2: the live tests run four processes and a browser on a 2-core machine.
  set_tests_properties(viewer.${name} PROPERTIES LABELS viewer TIMEOUT ${ARG_TIMEOUT} PROCESSORS 2
    FIXTURES_REQUIRED "esm_venv;${ARG_REQUIRES}" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;ESM_BUILD_DIR=${CMAKE_BINARY_DIR}")
  if(ARG_SETS_UP)
    set_tests_properties(viewer.${name} PROPERTIES FIXTURES_SETUP ${ARG_SETS_UP})
  endif()
endfunction()

esm_add_python_test(py.lcm_types_decode_a_debian_lcm_logger_log lcm_types_test.py PORT 7842)
