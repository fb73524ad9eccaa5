sixpack_module_tests(eval)
