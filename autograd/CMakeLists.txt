sixpack_module(autograd sixpack_core)
