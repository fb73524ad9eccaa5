sixpack_module_tests(data)
