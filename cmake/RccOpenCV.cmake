# OpenCV from Debian's per-module -dev packages (libopencv-core-dev, -imgproc-dev, ...), which
# ship neither OpenCVConfig.cmake nor opencv4.pc (those come with the libopencv-dev meta package,
# which pulls in every module). Defines RccOpenCV::<module> imported targets for the modules found.
find_path(RCC_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(_module core imgproc calib3d features2d aruco)
  find_library(RCC_OPENCV_${_module}_LIBRARY opencv_${_module})
  if(RCC_OPENCV_${_module}_LIBRARY)
    add_library(RccOpenCV::${_module} UNKNOWN IMPORTED)
    set_target_properties(RccOpenCV::${_module} PROPERTIES
      IMPORTED_LOCATION ${RCC_OPENCV_${_module}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${RCC_OPENCV_INCLUDE_DIR})
  endif()
endforeach()
foreach(_required core imgproc calib3d features2d)
  if(NOT TARGET RccOpenCV::${_required})
    message(FATAL_ERROR "OpenCV module ${_required} not found: apt-get install libopencv-${_required}-dev")
  endif()
endforeach()
