ss_add_module(NAME calib
  SOURCES src/calibrate.cpp src/detect.cpp src/boundary.cpp src/fit.cpp src/ellipse.cpp
  DEPS ss::core opencv_core opencv_imgproc nlohmann_json::nlohmann_json
  PRIVATE_DEPS Ceres::ceres)
