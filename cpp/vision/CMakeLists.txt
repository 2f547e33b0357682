# rcc_vision: synthetic stereo rendering, fiducial detection, triangulation and the model fit.
# Depends on rcc_core and OpenCV only (docs/design.md §2); aruco is used for the benchmark reference.
add_library(rcc_vision STATIC
  src/camera_model.cc
  src/renderer.cc
  src/detector.cc
  src/observation.cc
  src/model_fit.cc
  src/observer.cc
  src/annotate.cc
)
target_include_directories(rcc_vision PUBLIC include)
target_link_libraries(rcc_vision PUBLIC rcc_core RccOpenCV::core RccOpenCV::imgproc
  RccOpenCV::calib3d)
if(TARGET RccOpenCV::aruco)
  target_link_libraries(rcc_vision PUBLIC RccOpenCV::aruco)
else()
  message(FATAL_ERROR "rcc_vision needs OpenCV's aruco module: apt-get install libopencv-contrib-dev")
endif()
# The headers every file here parses, precompiled once for the library (compile time).
target_precompile_headers(rcc_vision PRIVATE <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp> <opencv2/imgproc.hpp> <vector> <string>)
