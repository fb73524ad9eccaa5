sixpack_module(data sixpack_render assimp::assimp sixpack_cholmod)
