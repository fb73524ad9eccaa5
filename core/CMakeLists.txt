sixpack_module(core Eigen3::Eigen fmt::fmt spdlog::spdlog opencv_core opencv_imgcodecs opencv_imgproc
               nlohmann_json::nlohmann_json yaml-cpp)
