sixpack_module(eval sixpack_train Open3D::Open3D)
