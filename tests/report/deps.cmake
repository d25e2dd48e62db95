# test_report: the image-diff tests draw and JPEG-encode synthetic images with OpenCV, and
# tests include shared helpers as "support/golden.h" (tests/support).
target_link_libraries(${exe} PRIVATE skinbot_opencv)
