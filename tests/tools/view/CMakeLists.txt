# tools/view: the viewer (label viewer). viewer.view.demo_log records the demo log once, with the real
# processes over LCM, for the recording test here and the video test in ../video.
esm_add_python_test(view.arm_drawn_from_the_robot_files_dh_table arm_model_test.py)
esm_add_python_test(view.demo_log record_demo_log.py PORT 7843 SETS_UP esm_demo_log)
esm_add_python_test(view.recording_holds_every_logged_message rrd_test.py REQUIRES esm_demo_log)
esm_add_python_test(view.live_arm_run_drawn_where_the_camera_is_with_rendered_images arm_view_test.py PORT 7846)
# Headless Chromium renders the web viewer on the CPU (SwiftShader): about 50 s measured, more when loaded.
esm_add_python_test(view.web_viewer_draws_a_live_run_in_chromium web_viewer_test.py PORT 7844 TIMEOUT 180)
