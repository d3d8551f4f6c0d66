# tools/video: esm-video, read back with Debian's python3-opencv (label viewer).
esm_add_python_test(video.one_frame_per_image_with_the_logged_corners video_test.py DEBIAN_PYTHON
  REQUIRES esm_demo_log)
