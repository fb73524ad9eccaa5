sixpack_module_tests(core)
