sixpack_module(render sixpack_core PkgConfig::OSMESA Threads::Threads)
