# The vision library: camera model, renderer, detector and model fit (links rcc_vision only).
rcc_add_gtest(rcc_vision_test
  SOURCES
    camera_model_test.cc
    renderer_test.cc
    observer_test.cc
  LIBS rcc_vision)
