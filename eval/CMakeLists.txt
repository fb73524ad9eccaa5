find_package(OpenMP REQUIRED)
sixpack_module(eval sixpack_train Open3D::Open3D OpenMP::OpenMP_CXX)
