# OpenCV is a test-only oracle: cv::FAST checks our FAST corners and scores, imgcodecs reads the
# real frames. The library itself never links it.
find_package(OpenCV REQUIRED COMPONENTS core features2d imgcodecs imgproc)
target_link_libraries(${test_name} PRIVATE ${OpenCV_LIBS})
target_include_directories(${test_name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
