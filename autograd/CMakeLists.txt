find_package(OpenMP REQUIRED)
sixpack_module(autograd sixpack_core)
# Only for detail::assign_product's two-thread split; Eigen's own threading stays off.
target_link_libraries(sixpack_autograd PRIVATE OpenMP::OpenMP_CXX)
