# The viewer, the video and the Python LCM types (label viewer). They run in the project's Python
# environment, which the fixture viewer.venv makes once per build folder (tools/py/venv.py); a
# demo log recorded once by viewer.demo_log (the real processes over LCM) feeds the rrd and video tests.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(venv_python ${CMAKE_BINARY_DIR}/venv/bin/python)
set(debian_python /usr/bin/python3)  # Debian's python3-opencv, for reading the video back
set(demo_dir ${CMAKE_BINARY_DIR}/tests/tools/demo)

add_test(NAME viewer.venv COMMAND ${debian_python} ${PROJECT_SOURCE_DIR}/tools/py/venv.py --build ${CMAKE_BINARY_DIR})
set_tests_properties(viewer.venv PROPERTIES LABELS viewer FIXTURES_SETUP esm_venv TIMEOUT 900)

# name, interpreter, script, LCM port (0: none), fixtures it needs (comma-separated), fixture it sets up (- none)
set(viewer_tests
  py.lcm_types_decode_a_debian_lcm_logger_log venv py/lcm_types_test.py 7842 esm_venv -
  view.arm_drawn_from_the_robot_files_dh_table venv view/arm_model_test.py 0 esm_venv -
  view.demo_log venv view/record_demo_log.py 7843 esm_venv esm_demo_log
  view.recording_holds_every_logged_message venv view/rrd_test.py 0 esm_venv,esm_demo_log -
  video.one_frame_per_image_with_the_logged_corners debian video/video_test.py 0 esm_venv,esm_demo_log -
  view.web_viewer_draws_a_live_run_in_chromium venv view/web_viewer_test.py 7844 esm_venv -)
while(viewer_tests)
  list(POP_FRONT viewer_tests name python script port requires sets_up)
  string(REPLACE "," ";" requires "${requires}")
  set(interpreter ${venv_python})
  if(python STREQUAL "debian")
    set(interpreter ${debian_python})
  endif()
  add_test(NAME viewer.${name}
    COMMAND ${interpreter} ${CMAKE_CURRENT_SOURCE_DIR}/${script} --build ${CMAKE_BINARY_DIR} --port ${port}
      --demo ${demo_dir})
  set_tests_properties(viewer.${name} PROPERTIES LABELS viewer TIMEOUT 120 PROCESSORS 2
    FIXTURES_REQUIRED "${requires}" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;ESM_BUILD_DIR=${CMAKE_BINARY_DIR}")
  if(NOT sets_up STREQUAL "-")
    set_tests_properties(viewer.${name} PROPERTIES FIXTURES_SETUP ${sets_up})
  endif()
endwhile()
# Headless Chromium renders the web viewer on the CPU (SwiftShader): about 50 s measured, more when loaded.
set_tests_properties(viewer.view.web_viewer_draws_a_live_run_in_chromium PROPERTIES TIMEOUT 180)
